# paper-scenario-1 with two discs crossing its first plan (solve seed 0) at 30 %, 60 % of the horizon, revealed within 3 m; written by benchmarks/bench_online.py (crossing_mission).
name: paper-scenario-1-crossing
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
  - 0.5
  - 0.5
  - 1.0471975511965976
  v:
  - -4
  - 4
  omega:
  - -1.0471975511965976
  - 1.0471975511965976
  radius: 0.0
  sensing: 3.0
obstacles:
- box:
  - 1.2
  - 1.4
  - 2.6
  - 2.6
- box:
  - 4.0
  - 3.6
  - 5.0
  - 5.2
- box:
  - 3.6
  - 0.0
  - 4.4
  - 1.8
- box:
  - 6.4
  - 2.0
  - 7.4
  - 3.6
- box:
  - 6.8
  - 4.6
  - 7.6
  - 6.0
regions:
  p1:
    box:
    - 1.0
    - 4.0
    - 3.0
    - 5.4
  p2:
    box:
    - 2.0
    - 3.4
    - 3.4
    - 5.0
  p3:
    box:
    - 8.4
    - 4.2
    - 9.6
    - 5.4
  p4:
    box:
    - 5.2
    - 0.4
    - 6.4
    - 1.4
  p5:
    box:
    - 8.4
    - 0.6
    - 9.6
    - 1.8
  p6:
    box:
    - 4.8
    - 2.2
    - 5.8
    - 3.0
spec: G[0,10] F[0,10] (p1 & p2) & (!p4 U[0,30] p3) & G[30,46] F[0,4] p5 & F[0,60]
  p6
moving_obstacles:
- name: disc1
  radius: 0.3
  start:
  - 16.7373
  - 0.3593
  velocity:
  - -0.4477
  - 0.2227
  revealed: true
- name: disc2
  radius: 0.3
  start:
  - -8.0044
  - -4.9021
  velocity:
  - 0.4649
  - 0.184
  revealed: true
