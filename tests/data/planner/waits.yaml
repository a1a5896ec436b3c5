# Regression mission: a 1 s window right after a keep-out ends: the robot must head for it during the previous local task.
name: waits
workspace: {box: [0, 0, 6, 6]}
tau: 0.1
robot: {start: [1, 1, 1.57], v: [-3, 3], omega: [-1, 1]}
regions:
  a: {box: [4, 4, 5, 5]}
  b: {box: [1, 4, 2, 5]}
spec: "F[30,31] a & F[50,50.5] b & G[0,29] !a & always[0,10] not b"
