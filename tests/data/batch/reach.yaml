# Small feasible mission for the batch tests: reach a goal box within 4 s around one obstacle.
name: reach
workspace: {box: [0, 0, 6, 4]}
tau: 0.2
robot:
  start: [0.5, 0.5, 0.0]
  v: [-3, 3]
  omega: [-1.0471975511965976, 1.0471975511965976]
obstacles:
  - {box: [2.5, 0.0, 3.2, 2.2]}
regions:
  goal: {box: [4.6, 0.4, 5.6, 1.4]}
spec: "F[0,4] goal"
