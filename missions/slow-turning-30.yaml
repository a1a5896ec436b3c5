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
  - {circle: {center: [8.2, 2.28], radius: 0.18}}
  - {box: [10.67, 3.18, 11.56, 4.06]}
  - {box: [4.69, 7.03, 5.1, 7.41]}
  - {box: [1.9, 6.52, 2.29, 7.31]}
  - {box: [10.46, 3.31, 11.25, 3.74]}
  - {box: [3.94, 3.42, 4.78, 3.97]}
  - {circle: {center: [11.49, 6.39], radius: 0.24}}
  - {circle: {center: [9.23, 7.4], radius: 0.2}}
  - {box: [4.9, 6.77, 5.36, 7.16]}
  - {box: [4.46, 3.52, 4.88, 4.12]}
  - {box: [0.7, 0.7, 1.18, 1.56]}
  - {box: [6.94, 4.9, 7.75, 5.6]}
  - {box: [4.62, 7.15, 5.06, 7.94]}
  - {circle: {center: [7.72, 7.53], radius: 0.24}}
  - {circle: {center: [4.55, 4.03], radius: 0.21}}
  - {circle: {center: [9.41, 7.36], radius: 0.18}}
  - {box: [10.44, 2.8, 11.11, 3.59]}
  - {circle: {center: [2.18, 6.86], radius: 0.31}}
  - {circle: {center: [4.38, 1.17], radius: 0.19}}
  - {box: [0.18, 6.11, 0.76, 6.85]}
regions:
  bay_a: {box: [10.0, 0.8, 11.0, 1.8]}
  bay_b: {box: [10.0, 6.2, 11.0, 7.2]}
  home: {box: [0.5, 3.5, 1.5, 4.5]}
  spill: {box: [5.0, 1.5, 7.0, 3.0]}
spec: "F[0,65] bay_a & F[50,110] bay_b & F[120,160] G[0,4] home & G[0,164] !spill"
