# A forward-only robot (v in [0, 0.5] m/s: it cannot reverse) that turns slowly (omega in
# [-0.5, 0.5] rad/s, a turning radius v/omega of 1 m at full speed) in a 12 x 8 m room with
# 30 obstacles: first the desk behind it, then three docks in turn, never entering the hazard
# in the middle.
#   - Tests that the planner's edges leave time to turn in place towards each new heading,
#     from the start heading on (the robot starts facing the west wall, the desk is east of
#     it: a half-turn, 6.3 s, before it can move), so that IPOPT can follow the plan (issue 22:
#     such robots gave up after 4 plans; before the fix 2 of 6 seeds here needed a re-plan).
#   - Feasible: a stop-and-turn witness (tests/test_planner_forward.py: it turns in place at
#     0.8 omega_max and drives at 0.5 v_max) is at the desk at 12 s, in dock_a at 55 s, in
#     dock_b at 88 s and in dock_c at 128 s, and stays there.
name: forward-only-30
workspace: {box: [0, 0, 12, 8]}
tau: 0.2
robot:
  start: [0.8, 0.8, 3.1416]
  v: [0, 0.5]
  omega: [-0.5, 0.5]
  radius: 0.18
obstacles:
  - {box: [0.42, 4.08, 0.95, 4.51]}
  - {circle: {center: [5.13, 0.61], radius: 0.24}}
  - {circle: {center: [8.37, 7.14], radius: 0.32}}
  - {circle: {center: [6.44, 6.59], radius: 0.25}}
  - {circle: {center: [11.07, 4.56], radius: 0.2}}
  - {box: [3.94, 3.99, 4.61, 4.56]}
  - {circle: {center: [0.71, 2.05], radius: 0.27}}
  - {circle: {center: [0.56, 5.84], radius: 0.17}}
  - {circle: {center: [6.31, 1.61], radius: 0.29}}
  - {circle: {center: [9.55, 0.55], radius: 0.18}}
  - {box: [2.57, 7.21, 3.18, 7.64]}
  - {box: [0.65, 2.31, 1.47, 2.79]}
  - {box: [3.07, 0.07, 3.39, 0.86]}
  - {circle: {center: [11.18, 4.51], radius: 0.32}}
  - {circle: {center: [2.7, 5.25], radius: 0.19}}
  - {circle: {center: [2.91, 0.99], radius: 0.33}}
  - {box: [4.4, 7.16, 4.87, 7.61]}
  - {box: [11.12, 2.28, 11.69, 2.77]}
  - {box: [3.82, 4.09, 4.47, 4.54]}
  - {circle: {center: [0.63, 2.16], radius: 0.26}}
  - {circle: {center: [11.43, 6.32], radius: 0.17}}
  - {box: [10.88, 5.81, 11.5, 6.62]}
  - {circle: {center: [6.13, 6.72], radius: 0.3}}
  - {circle: {center: [11.15, 4.51], radius: 0.2}}
  - {box: [0.52, 7.23, 1.19, 7.7]}
  - {circle: {center: [7.34, 4.22], radius: 0.15}}
  - {box: [0.26, 3.78, 0.98, 4.32]}
  - {circle: {center: [7.85, 0.81], radius: 0.18}}
  - {box: [11.15, 0.5, 11.71, 0.88]}
  - {box: [6.16, 6.66, 6.64, 7.05]}
regions:
  desk: {box: [1.4, 0.3, 2.2, 1.3]}
  dock_a: {box: [9.5, 1.0, 10.5, 2.0]}
  dock_b: {box: [9.5, 6.0, 10.5, 7.0]}
  dock_c: {box: [1.5, 6.0, 2.5, 7.0]}
  hazard: {box: [5.2, 3.2, 6.8, 4.8]}
spec: "F[0,14] desk & F[0,60] dock_a & F[40,100] dock_b & F[80,140] dock_c & G[0,140] !hazard"
