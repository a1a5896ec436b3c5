# BROKEN on purpose: robot.start has two numbers instead of three (bad input, status error).
name: broken
workspace: {box: [0, 0, 6, 4]}
tau: 0.2
robot:
  start: [0.5, 0.5]
regions:
  goal: {box: [4.6, 0.4, 5.6, 1.4]}
spec: "F[0,4] goal"
