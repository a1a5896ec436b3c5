# A slow-turning robot that reverses only slowly (v in [-0.2, 0.5] m/s, omega in [-0.4, 0.4]
# rad/s: a turning radius of 1.25 m at full speed, a half-turn in 7.9 s) in a 12 x 8 m room
# with 30 obstacles: visit two bays, avoid the spill, then stay 4 s at home.
#   - Tests that plans among many obstacles leave a slow turner time to turn at corners and
#     from its start heading, so that IPOPT can follow them (issue 22).
#   - Feasible: a stop-and-turn witness (tests/test_planner_forward.py: forward only, turns in
#     place at 0.8 omega_max, drives at 0.5 v_max) is in bay_a at 51 s, in bay_b at 88 s and
#     home at 140 s, where it stays.
name: slow-turning-30
workspace: {box: [0, 0, 12, 8]}
tau: 0.2
robot:
  start: [1.0, 4.0, 0.0]
  v: [-0.2, 0.5]
  omega: [-0.4, 0.4]
  radius: 0.18
obstacles:
  - {box: [3.86, 1.18, 4.2, 1.8]}
  - {circle: {center: [1.18, 1.05], radius: 0.32}}
  - {circle: {center: [4.84, 7.43], radius: 0.32}}
  - {circle: {center: [6.53, 0.85], radius: 0.19}}
  - {box: [10.81, 3.45, 11.15, 4.17]}
  - {box: [7.41, 7.28, 7.88, 7.82]}
  - {circle: {center: [7.89, 0.56], radius: 0.18}}
  - {circle: {center: [2.37, 2.07], radius: 0.25}}
  - {circle: {center: [7.32, 5.27], radius: 0.33}}
  - {box: [0.49, 6.47, 0.88, 6.92]}
  - {circle: {center: [4.29, 3.02], radius: 0.32}}
  - {circle: {center: [1.54, 2.87], radius: 0.32}}
  - {box: [1.9, 0.37, 2.52, 0.76]}
  - {circle: {center: [8.2, 2.28], radius: 0.18}}
  - {box: [9.1, 7.1, 9.88, 7.89]}
  - {box: [1.9, 6.52, 2.29, 7.31]}
  - {circle: {center: [11.38, 5.13], radius: 0.26}}
  - {box: [0.8, 5.02, 1.64, 5.42]}
  - {circle: {center: [11.49, 6.39], radius: 0.24}}
  - {circle: {center: [6.59, 7.07], radius: 0.18}}
  - {circle: {center: [0.6, 2.2], radius: 0.3}}
  - {box: [3.9, 6.12, 4.58, 6.66]}
  - {box: [3.03, 7.1, 3.66, 7.55]}
  - {circle: {center: [11.22, 2.63], radius: 0.15}}
  - {circle: {center: [6.19, 3.75], radius: 0.17}}
  - {circle: {center: [10.55, 7.57], radius: 0.18}}
  - {circle: {center: [8.99, 0.69], radius: 0.16}}
  - {circle: {center: [7.34, 1.97], radius: 0.18}}
  - {circle: {center: [4.55, 4.03], radius: 0.21}}
  - {circle: {center: [3.9, 0.41], radius: 0.18}}
regions:
  bay_a: {box: [10.0, 0.8, 11.0, 1.8]}
  bay_b: {box: [10.0, 6.2, 11.0, 7.2]}
  home: {box: [0.5, 3.5, 1.5, 4.5]}
  spill: {box: [5.0, 1.5, 7.0, 3.0]}
spec: "F[0,65] bay_a & F[50,110] bay_b & F[120,160] G[0,4] home & G[0,164] !spill"
