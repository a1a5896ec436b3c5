# Infeasible, proved at once (reason "unreachable", with a certificate in report.json): the goal is too far.
#   - The goal is about 26 m from the start, but v_max x 5 s = 10 m: no trajectory of the
#     unicycle (|v| <= 2 m/s) gets there within F[0,5], whatever the planner does.
name: infeasible-too-far
workspace: {box: [0, 0, 30, 4]}
tau: 0.1
robot:
  start: [1.0, 2.0, 0.0]
  v: [-2, 2]
  omega: [-1.0, 1.0]
obstacles: []
regions:
  goal: {box: [27.0, 1.0, 29.0, 3.0]}
expect: infeasible  # batch/CI: a run that proves it passes
spec: "F[0,5] goal"
