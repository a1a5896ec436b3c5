# Random mission seed 576 (tests/randmission.py: random_mission(576)), kept from
# benchmarks/bench_random.py (seeds 0..999, 10 s limit) for examination: feasible (the
# generator's stop-and-turn witness at 0.5 v_max is accepted by `stlctl check`), but
# `solve` says infeasible.
# Two sub-tasks, one obstacle, and the planner runs out of time in local task 1
# (F[4.95,15.3] vault and G[11.8,15.3] cliff in one local task): a reach and a stay
# that do not plan together (issue 13, item 3).
# tests/test_random_missions.py solves it and, when it says solved, judges the result twice.
name: random-576
workspace:
  polygon:
  - [2.19, 2.2]
  - [2.19, 17.52]
  - [12.39, 17.52]
  - [12.39, 12.27]
  - [5.64, 12.27]
  - [5.64, 4.47]
  - [12.39, 4.47]
  - [12.39, 2.2]
tau: 0.05
robot:
  model: unicycle
  start: [3.555, 14.594, -1.141804]
  v: [-1.12, 1.12]
  omega: [-1.18, 1.18]
  radius: 0.12
obstacles:
- box: [2.564, 2.281, 3.64, 3.811]
regions:
  vault:
    box: [4.212, 9.461, 5.265, 10.71]
  cliff:
    circle:
      center: [4.871, 8.471]
      radius: 0.601
spec: F[4.95,15.3] vault & G[11.8,15.65] cliff
