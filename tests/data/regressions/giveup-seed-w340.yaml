# Wide random mission seed 340 (tests/randmission.py: random_case(340, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up (planner_budget, 61 attempts,
# 10 backtracks, 11.5 s CPU): a forward-only robot turning at 0.58 rad/s; local task 3 ends
# with an exact-time stay F[20.25,20.25] G[0,4.5] (well | cliff), and the tour took the
# piece nearer as the crow flies, the cliff pocket, from where local task 4 (a 4-s stay in
# the bay next to the well) spent 14 s getting out and left too little time for the
# exact-time visit G[46.95,46.95] cliff2 far left.  Since the last union of a local task is
# entered at the piece that also heads for the targets after the task (tour's `then`), it
# stays in the well and solves on its first plan (1.1 s CPU).
name: random-340
workspace:
  box: [-0.6, -0.94, 8.84, 4.5]
tau: 0.15
robot:
  model: unicycle
  start: [2.186, 3.217, -0.380104]
  v: [0.0, 2.05]
  omega: [-0.581, 0.581]
  radius: 0.1
obstacles:
- circle:
    center: [0.061, -0.286]
    radius: 0.294
- box: [6.397, 3.216, 7.457, 4.43]
- box: [-0.351, 0.697, 0.033, 1.201]
- box: [-0.396, -0.792, -0.044, -0.344]
- polygon:
  - [8.034, 3.521]
  - [8.005, 3.738]
  - [7.78, 3.82]
  - [7.443, 3.899]
  - [7.502, 3.568]
  - [7.519, 3.304]
  - [7.868, 3.229]
- box: [5.799, -0.321, 6.467, 0.707]
- circle:
    center: [7.352, 0.654]
    radius: 0.688
- box: [4.474, 0.396, 5.694, 1.428]
- circle:
    center: [1.525, 2.128]
    radius: 0.324
- circle:
    center: [8.293, 3.446]
    radius: 0.199
- box: [0.377, 3.535, 0.663, 3.723]
- circle:
    center: [2.108, 1.895]
    radius: 0.197
- box: [5.47, -0.397, 5.826, 0.313]
- box: [5.738, -0.254, 6.72, 0.372]
- box: [5.722, -0.597, 6.144, -0.347]
- polygon:
  - [2.326, -0.858]
  - [2.874, -0.569]
  - [2.575, -0.015]
  - [2.135, -0.318]
- polygon:
  - [4.581, 0.587]
  - [5.027, 0.175]
  - [5.889, 0.216]
  - [5.764, 1.497]
  - [4.948, 1.275]
- polygon:
  - [3.354, -0.165]
  - [4.195, -0.128]
  - [3.778, 0.611]
- box: [3.795, 0.038, 4.551, 0.728]
- box: [4.219, 0.394, 4.463, 0.834]
- box: [1.449, 0.685, 2.827, 1.591]
- box: [3.444, -0.289, 4.076, 0.283]
- circle:
    center: [7.807, 3.345]
    radius: 0.483
- polygon:
  - [1.953, 3.91]
  - [1.675, 4.247]
  - [1.301, 3.88]
  - [1.67, 3.601]
- box: [4.194, 0.207, 4.652, 0.499]
- box: [2.582, 0.09, 3.23, 1.074]
- polygon:
  - [3.193, 0.15]
  - [3.244, 0.264]
  - [3.181, 0.36]
  - [3.068, 0.355]
  - [2.951, 0.283]
  - [2.981, 0.116]
  - [3.1, 0.103]
- box: [5.628, 3.642, 5.976, 3.866]
- polygon:
  - [4.024, 3.639]
  - [3.815, 3.745]
  - [3.793, 3.529]
  - [3.949, 3.456]
- polygon:
  - [0.729, 0.58]
  - [0.019, 0.171]
  - [0.072, -0.535]
  - [0.98, -0.6]
- circle:
    center: [6.237, 0.606]
    radius: 0.704
- circle:
    center: [2.021, 0.875]
    radius: 0.294
- box: [1.146, 0.087, 2.526, 1.371]
regions:
  shed:
    box: [3.44, 1.745, 5.393, 2.904]
  pit:
    box: [-0.352, 1.612, 1.862, 3.564]
  pad:
    circle:
      center: [7.697, 2.415]
      radius: 0.911
  well:
    circle:
      center: [4.529, 2.339]
      radius: 0.555
  cliff:
    box: [6.112, -0.509, 7.602, 0.812]
  bay:
    box: [4.844, 1.687, 5.651, 2.538]
  cliff2:
    box: [0.038, 2.786, 0.885, 3.476]
  moat:
    box: [7.071, -0.604, 7.661, 0.212]
  loft:
    polygon:
    - [1.063, 0.524]
    - [1.208, -0.002]
    - [1.676, -0.241]
    - [2.132, 0.397]
    - [1.837, 0.893]
    - [1.33, 0.737]
  ridge:
    circle:
      center: [1.448, 1.184]
      radius: 0.933
spec: G[0,46.95] !ridge & F[24.9,41.25] G[0,4.05] bay & G[1.8,5.1] F[1.05,3] (shed | pit) & (!moat U[5.85,15.45]
  pad) & G[46.95,46.95] cliff2 & G[14.25,34.05] !loft & F[20.25,20.25] G[0,4.5] (well | cliff)
