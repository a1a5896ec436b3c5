# Random mission seed 635 (tests/randmission.py: random_mission(635)), kept from
# benchmarks/bench_random.py (seeds 0..999, 10 s limit) for examination: feasible (the
# generator's stop-and-turn witness at 0.5 v_max is accepted by `stlctl check`), but
# `solve` says infeasible.
# local task 3 [10.7,11.95] failed: F[5.95,11.95] cove is planned only in its last
# piece [10.7,11.95] (1.25 s), cut short by the ends of two unrelated G !p windows;
# the witness reaches cove in [5.95,9.95], a piece the planner never aims at.
# tests/test_random_missions.py solves it and, when it says solved, judges the result twice.
name: random-635
workspace:
  box: [2.66, -2.46, 7.63, 2.62]
tau: 0.05
robot:
  model: unicycle
  start: [6.707, 0.194, 2.8695]
  v: [-0.71, 0.71]
  omega: [-1.13, 1.13]
  radius: 0.0
obstacles:
- box: [6.494, -1.544, 7.134, -0.426]
- polygon:
  - [4.369, 0.094]
  - [4.769, -0.694]
  - [5.536, 0.104]
- box: [3.018, -2.126, 3.466, -1.786]
regions:
  cove:
    box: [4.305, -1.87, 5.353, -0.63]
  deck:
    polygon:
    - [3.346, 0.739]
    - [3.446, -0.08]
    - [3.93, 0.347]
  pit:
    box: [6.606, -2.418, 7.248, -1.682]
spec: G[0,9.95] !pit & G[0,10.7] !deck & F[5.95,11.95] cove
