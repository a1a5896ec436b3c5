# paper-scenario-2 with two discs crossing its first plan (solve seed 0) at 30 %, 60 % of the horizon, revealed within 3 m; written by benchmarks/bench_online.py (crossing_mission).
name: paper-scenario-2-crossing
workspace:
  box:
  - 0
  - 0
  - 10
  - 6
tau: 0.1
robot:
  model: unicycle
  start:
  - 1.0
  - 1.0
  - 1.5707963267948966
  v:
  - -4
  - 4
  omega:
  - -1.0471975511965976
  - 1.0471975511965976
  sensing: 3.0
obstacles:
- box:
  - 3.0
  - 0.8
  - 4.0
  - 3.2
- box:
  - 3.2
  - 4.4
  - 4.2
  - 6.0
- box:
  - 6.4
  - 1.4
  - 7.4
  - 3.4
regions:
  p1:
    box:
    - 0.8
    - 4.4
    - 2.2
    - 5.6
  p2:
    box:
    - 8.2
    - 4.2
    - 9.5
    - 5.4
  p3:
    box:
    - 8.2
    - 0.5
    - 9.5
    - 1.7
  p4:
    box:
    - 0.0
    - 2.6
    - 1.8
    - 3.3
  p5:
    box:
    - 5.2
    - 3.8
    - 6.2
    - 6.0
spec: (!p4 U[0,20] p1) & (!p5 U[20,40] p2) & F[0,60] p3
moving_obstacles:
- name: disc1
  radius: 0.3
  start:
  - 3.6276
  - 11.9387
  velocity:
  - 0.2495
  - -0.4333
  revealed: true
- name: disc2
  radius: 0.3
  start:
  - -9.7581
  - 1.6574
  velocity:
  - 0.4998
  - 0.0147
  revealed: true
