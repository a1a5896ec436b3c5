# Wide random mission seed 562 (tests/randmission.py: random_case(562, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up (planner_budget, 61 attempts,
# 10 backtracks, 7.5 s CPU): a slow forward-only robot (0.42 m/s, cap 0.25 m/s, 0.83 rad/s)
# whose local task 2 [29.35,40.4] only keeps clear of two regions before an exact-time stay
# F[42.7,42.7] G[0,1.75] deck 2.3 m away.  Its best-effort lookahead was one straight edge
# to the deck that a 3.7-s turn left no time to finish, so it was cut to nothing and the
# robot never left its spot; now the part of the edge the time leaves is driven (rrt's
# _part_edge) and it solves on its first plan (0.8 s CPU).
name: random-562
workspace:
  polygon:
  - [10.69, 1.57]
  - [1.43, 1.57]
  - [1.43, 4.24]
  - [8.05, 4.24]
  - [8.05, 8.87]
  - [10.69, 8.87]
tau: 0.05
robot:
  model: unicycle
  start: [2.712, 3.141, -2.397193]
  v: [0.0, 0.42]
  omega: [-0.832, 0.832]
  radius: 0.17
obstacles:
- circle:
    center: [8.907, 3.538]
    radius: 0.366
- polygon:
  - [9.674, 2.671]
  - [9.257, 2.898]
  - [9.643, 3.135]
- polygon:
  - [8.615, 3.473]
  - [7.6, 3.009]
  - [7.974, 4.124]
- polygon:
  - [3.35, 2.905]
  - [3.186, 2.909]
  - [3.154, 1.6]
  - [3.318, 1.6]
- polygon:
  - [3.36, 3.345]
  - [3.381, 4.21]
  - [3.217, 4.21]
  - [3.196, 3.349]
regions:
  well:
    box: [6.517, 2.568, 7.754, 3.546]
  den:
    polygon:
    - [5.74, 2.575]
    - [5.95, 3.019]
    - [6.398, 3.138]
    - [6.69, 2.862]
    - [6.553, 2.481]
    - [6.093, 2.314]
  deck:
    box: [3.847, 3.399, 4.64, 4.177]
  vault:
    polygon:
    - [9.481, 1.962]
    - [9.553, 2.35]
    - [9.686, 2.703]
    - [10.107, 2.582]
    - [10.124, 2.252]
    - [9.988, 1.934]
  ramp:
    polygon:
    - [10.195, 4.804]
    - [10.497, 4.334]
    - [10.31, 3.944]
    - [9.935, 3.829]
    - [9.477, 3.918]
    - [9.658, 4.538]
spec: G[0,40.4] (!vault & !ramp) & F[0,29.35] (well & !den) & G[12.95,44.45] !(ramp | vault | ramp) &
  F[42.7,42.7] G[0,1.75] deck
