# Wide random mission seed 687 (tests/randmission.py: random_case(687, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up (planner_budget, 330 attempts,
# 10 backtracks, 3.0 s CPU): the until !deck2 U[0,38.8] (moat & !dune), split by the
# breakpoints, has its last piece in local task 3 [31.4,41.4] with the patrol
# G[35.2,40.2] F[0,1.2] marsh 2 m away; the way to the moat and back did not fit before the
# patrol's first window.  The planner raised the speed cap to v_max (0.41 -> 0.69 m/s)
# before it tried the until's φ2 in an earlier piece, and at v_max only the patrol was named
# failing, which pulled nothing.  Now the last piece of a split until or F in a failed local
# task is met earlier first, whichever of its targets failed, before the cap is raised: the
# first plan at the nominal cap solves (0.7 s CPU).
name: random-687
workspace:
  polygon:
  - [16.2, 0.78]
  - [1.57, 0.78]
  - [1.57, 7.95]
  - [6.43, 7.95]
  - [6.43, 3.36]
  - [11.21, 3.36]
  - [11.21, 7.95]
  - [16.2, 7.95]
tau: 0.2
robot:
  model: unicycle
  start: [4.164, 2.859, 0.362293]
  v: [-0.69, 0.69]
  omega: [-1.336, 1.336]
  radius: 0.07
obstacles:
- box: [7.581, 1.951, 8.975, 3.319]
- box: [13.748, 1.319, 14.446, 1.927]
- circle:
    center: [12.196, 4.382]
    radius: 0.223
- polygon:
  - [14.984, 1.762]
  - [15.232, 1.497]
  - [15.16, 1.235]
  - [14.79, 1.222]
  - [14.746, 1.519]
- circle:
    center: [13.596, 7.184]
    radius: 0.546
- circle:
    center: [14.553, 7.144]
    radius: 0.733
- circle:
    center: [15.839, 1.97]
    radius: 0.256
- polygon:
  - [14.356, 4.565]
  - [14.706, 4.775]
  - [14.71, 4.502]
- polygon:
  - [13.621, 1.427]
  - [13.791, 2.136]
  - [14.324, 1.969]
- circle:
    center: [13.489, 7.15]
    radius: 0.34
- circle:
    center: [6.307, 2.198]
    radius: 0.454
- circle:
    center: [13.542, 2.332]
    radius: 0.564
- box: [12.831, 5.192, 14.043, 6.45]
- circle:
    center: [7.272, 2.217]
    radius: 0.353
- circle:
    center: [13.699, 6.777]
    radius: 0.265
- circle:
    center: [8.091, 2.102]
    radius: 0.57
- box: [11.779, 1.353, 12.617, 1.815]
- box: [13.688, 2.818, 14.734, 3.784]
- polygon:
  - [14.723, 5.217]
  - [14.946, 5.42]
  - [15.349, 5.372]
  - [15.396, 5.072]
  - [15.224, 4.771]
  - [14.985, 4.865]
- circle:
    center: [14.829, 1.679]
    radius: 0.456
- polygon:
  - [14.201, 6.963]
  - [14.952, 5.666]
  - [14.865, 4.637]
  - [13.624, 3.915]
  - [13.007, 4.868]
  - [13.37, 5.97]
- circle:
    center: [5.431, 3.226]
    radius: 0.213
- circle:
    center: [13.664, 3.151]
    radius: 0.344
- circle:
    center: [5.415, 1.48]
    radius: 0.323
- polygon:
  - [15.355, 3.904]
  - [15.773, 3.623]
  - [16.038, 3.219]
  - [15.766, 2.899]
  - [15.316, 2.925]
  - [15.022, 3.085]
  - [14.88, 3.529]
- box: [11.747, 1.875, 12.289, 2.393]
- polygon:
  - [4.185, 2.519]
  - [4.229, 2.621]
  - [1.6, 3.732]
  - [1.6, 3.611]
- polygon:
  - [4.406, 2.425]
  - [8.231, 0.81]
  - [8.516, 0.81]
  - [4.45, 2.528]
regions:
  deck:
    polygon:
    - [5.518, 5.029]
    - [5.945, 5.195]
    - [6.135, 4.892]
    - [5.991, 4.616]
    - [5.647, 4.49]
  shed:
    box: [4.794, 4.123, 5.509, 4.994]
  yard:
    circle:
      center: [5.084, 6.388]
      radius: 0.63
  reef:
    polygon:
    - [7.029, 3.052]
    - [7.432, 3.08]
    - [7.764, 2.694]
    - [7.419, 2.461]
    - [7.017, 2.345]
    - [6.879, 2.658]
  moat:
    circle:
      center: [4.378, 6.815]
      radius: 0.992
  dune:
    box: [4.453, 6.216, 5.043, 6.751]
  marsh:
    circle:
      center: [4.83, 3.565]
      radius: 0.611
  pond:
    circle:
      center: [4.116, 2.102]
      radius: 0.868
  dock:
    box: [5.507, 1.722, 6.405, 3.094]
  deck2:
    circle:
      center: [8.9, 2.337]
      radius: 0.409
spec: F[6.6,6.6] G[1.8,6.4] (deck & !shed) & G[46.2,47.4] F[0,1.8] pond & (!deck2 U[0,38.8] (moat & !dune))
  & G[35.2,40.2] F[0,1.2] marsh & (!dock U[8.8,31.4] (yard | reef))
