# Random mission seed 220 (tests/randmission.py: random_mission(220)), kept from
# benchmarks/bench_random.py (seeds 0..999, 10 s limit) for examination: feasible (the
# generator's stop-and-turn witness at 0.5 v_max is accepted by `stlctl check`), but
# `solve` says infeasible.
# The planner gives up (local task 3 [9.5,10.4] failed after 330 attempts and 10
# backtracks; failing: F[9.5,10.4] loft). The decomposition (eq. 14) plans only the last
# piece of F[0,10.4] loft, after F[4.7,9.5] dock has been squeezed into [9.4,9.5]; the
# witness visits loft first, then dock: the order the last-piece rule cannot express.
# tests/test_random_missions.py solves it and, when it says solved, judges the result twice.
name: random-220
workspace:
  polygon:
  - [14.55, 8.23]
  - [0.48, 8.23]
  - [0.48, 5.86]
  - [10.79, 5.86]
  - [10.79, 1.71]
  - [14.55, 1.71]
tau: 0.1
robot:
  model: unicycle
  start: [6.778, 7.052, 0.441593]
  v: [-2.39, 2.39]
  omega: [-0.896, 0.896]
  radius: 0.22
obstacles:
- circle:
    center: [9.647, 6.926]
    radius: 0.189
- box: [10.911, 3.54, 11.487, 4.068]
- box: [10.816, 4.83, 12.15, 6.298]
- polygon:
  - [13.142, 3.317]
  - [13.474, 3.227]
  - [13.551, 3.472]
  - [13.288, 3.548]
- box: [12.0, 4.719, 13.536, 6.523]
- box: [11.417, 4.947, 12.089, 5.305]
- box: [12.411, 2.568, 13.579, 4.954]
- box: [13.457, 6.152, 14.505, 6.798]
- polygon:
  - [11.487, 4.549]
  - [10.943, 3.133]
  - [11.889, 2.274]
  - [12.756, 2.137]
  - [13.487, 2.895]
  - [13.501, 3.756]
  - [12.673, 4.138]
- circle:
    center: [13.291, 7.198]
    radius: 0.796
- box: [12.831, 3.416, 13.243, 4.326]
- polygon:
  - [13.999, 6.0]
  - [13.996, 7.695]
  - [12.172, 7.976]
  - [11.619, 6.846]
  - [12.495, 5.716]
- box: [9.783, 6.311, 10.713, 7.079]
- box: [12.548, 5.917, 14.204, 7.401]
- polygon:
  - [2.786, 6.629]
  - [2.349, 5.964]
  - [2.966, 6.072]
- box: [12.745, 5.771, 13.353, 6.183]
- polygon:
  - [14.262, 3.69]
  - [13.931, 4.699]
  - [13.065, 4.513]
  - [13.362, 3.878]
- circle:
    center: [11.692, 5.177]
    radius: 0.868
- box: [11.061, 6.841, 11.919, 7.395]
- box: [12.153, 4.011, 13.757, 5.035]
- polygon:
  - [10.791, 6.48]
  - [12.335, 5.833]
  - [13.276, 7.269]
  - [11.834, 8.1]
- circle:
    center: [9.795, 7.218]
    radius: 0.42
- polygon:
  - [11.928, 7.877]
  - [11.867, 6.943]
  - [13.015, 6.563]
  - [13.208, 7.392]
- box: [13.257, 7.344, 13.953, 8.02]
- circle:
    center: [11.316, 7.646]
    radius: 0.551
- box: [1.181, 6.515, 1.659, 6.917]
- box: [13.167, 5.173, 14.393, 6.291]
- box: [12.494, 6.652, 13.506, 7.652]
- circle:
    center: [11.97, 5.378]
    radius: 0.42
regions:
  dock:
    polygon:
    - [5.49, 6.27]
    - [6.333, 5.927]
    - [6.326, 6.972]
    - [5.695, 7.441]
    - [5.143, 6.784]
  loft:
    box: [1.984, 6.937, 2.638, 7.405]
  cliff:
    polygon:
    - [11.328, 3.591]
    - [12.073, 3.365]
    - [12.185, 4.221]
    - [11.792, 4.696]
    - [10.938, 4.575]
spec: G[0,9.4] !cliff & F[4.7,9.5] dock & F[0,10.4] loft
