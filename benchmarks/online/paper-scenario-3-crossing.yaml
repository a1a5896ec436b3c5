# paper-scenario-3 with two discs crossing its first plan (solve seed 0) at 30 %, 60 % of the horizon, revealed within 3 m; written by benchmarks/bench_online.py (crossing_mission).
name: paper-scenario-3-crossing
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
  - 0.0
  v:
  - -4
  - 4
  omega:
  - -1.0471975511965976
  - 1.0471975511965976
  sensing: 3.0
obstacles:
- box:
  - 4.2
  - 0.0
  - 5.0
  - 2.4
- box:
  - 2.0
  - 3.4
  - 3.0
  - 4.8
- box:
  - 6.8
  - 2.6
  - 7.6
  - 4.6
regions:
  p1:
    box:
    - 2.4
    - 0.4
    - 3.6
    - 1.6
  p2:
    box:
    - 4.8
    - 4.2
    - 6.0
    - 5.4
  p3:
    box:
    - 8.2
    - 4.2
    - 9.4
    - 5.4
  p4:
    box:
    - 8.2
    - 0.6
    - 9.4
    - 1.8
spec: F[0,10] G[0,5] p1 & F[0,25] p2 & F[30,40] G[0,5] p3 & F[30,50] p4
moving_obstacles:
- name: disc1
  radius: 0.3
  start:
  - 5.3753
  - 12.2753
  velocity:
  - 0.0525
  - -0.4972
  revealed: true
- name: disc2
  radius: 0.3
  start:
  - 19.4148
  - -4.9951
  velocity:
  - -0.3722
  - 0.3339
  revealed: true
