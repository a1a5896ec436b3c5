# Wide random mission seed 474 (tests/randmission.py: random_case(474, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up (time_limit while planning
# local task 2, 19.9 s CPU at the 60 s wall limit under load): in a U-shaped room (K = 1810)
# the patrol G[36.75,172.35] F[0,52.2] (loft & !pit) in one arm and three windows at hall in
# the other, 12 m apart as the crow flies and 17 m round the U.  The patrol's stay ended when
# the straight line to hall still fitted its window, so every attempt left the patrol too
# late, and each failed tree spent ~1 s.  Now the stay leaves time for the way through the
# free space (the distance fields): solved on its first plan (4.0 s CPU).
name: random-474
workspace:
  polygon:
  - [11.66, -2.2]
  - [-1.9, -2.2]
  - [-1.9, 7.25]
  - [0.95, 7.25]
  - [0.95, 0.15]
  - [9.3, 0.15]
  - [9.3, 7.25]
  - [11.66, 7.25]
tau: 0.15
robot:
  model: unicycle
  start: [11.073, 4.141, 0.960693]
  v: [-1.04, 2.08]
  omega: [-1.112, 1.112]
  radius: 0.06
obstacles:
- box: [-1.729, -2.038, -1.449, -1.696]
- box: [-0.144, 1.52, 0.826, 2.34]
- polygon:
  - [11.3, -1.68]
  - [11.485, -1.863]
  - [11.268, -1.94]
  - [11.112, -2.083]
  - [10.918, -1.864]
  - [11.041, -1.711]
  - [11.189, -1.53]
- polygon:
  - [0.623, 1.599]
  - [0.373, 1.627]
  - [0.559, 1.848]
- box: [-1.45, -2.163, -0.746, -1.613]
- circle:
    center: [2.292, -1.917]
    radius: 0.256
- circle:
    center: [0.905, -1.757]
    radius: 0.192
- circle:
    center: [0.443, 2.066]
    radius: 0.459
- polygon:
  - [1.7, -1.89]
  - [1.588, -1.574]
  - [1.826, -1.528]
  - [1.953, -1.737]
- circle:
    center: [-1.333, 3.694]
    radius: 0.166
- polygon:
  - [8.259, -1.79]
  - [8.345, -1.637]
  - [8.522, -1.551]
  - [8.757, -1.744]
  - [8.582, -1.945]
  - [8.373, -2.054]
- polygon:
  - [0.216, 0.368]
  - [-0.011, 0.503]
  - [-0.013, 0.685]
  - [0.173, 0.844]
  - [0.292, 0.563]
- polygon:
  - [3.165, 0.107]
  - [3.415, -0.041]
  - [3.371, -0.325]
  - [3.118, -0.274]
  - [2.963, -0.057]
- circle:
    center: [9.817, 3.823]
    radius: 0.47
- box: [-1.575, 2.823, -0.887, 3.527]
- polygon:
  - [10.591, 7.08]
  - [11.015, 6.746]
  - [10.406, 6.269]
  - [9.981, 6.853]
- box: [0.013, 6.305, 0.589, 6.873]
- polygon:
  - [10.035, -2.045]
  - [9.992, -1.665]
  - [10.236, -1.52]
  - [10.417, -1.595]
  - [10.557, -1.872]
  - [10.368, -2.112]
- polygon:
  - [0.206, -2.036]
  - [0.2, -1.899]
  - [0.31, -1.855]
  - [0.452, -1.862]
  - [0.522, -1.986]
  - [0.374, -2.071]
  - [0.254, -2.154]
- box: [-1.793, 2.212, -0.959, 4.004]
- box: [9.706, 3.743, 10.506, 4.319]
- polygon:
  - [-1.158, -0.79]
  - [-1.217, -0.437]
  - [-0.987, -0.299]
  - [-0.857, -0.589]
- circle:
    center: [-1.434, -0.418]
    radius: 0.425
- circle:
    center: [11.02, -1.944]
    radius: 0.201
- box: [6.997, -2.156, 7.677, -1.434]
- circle:
    center: [0.417, 5.548]
    radius: 0.329
- polygon:
  - [-0.503, 5.421]
  - [-0.499, 5.257]
  - [0.92, 5.287]
  - [0.92, 5.451]
- polygon:
  - [-0.723, 5.416]
  - [-1.87, 5.391]
  - [-1.87, 5.227]
  - [-0.719, 5.252]
- polygon:
  - [-0.668, 2.827]
  - [-0.671, 2.993]
  - [-1.87, 2.967]
  - [-1.87, 2.801]
- polygon:
  - [-0.448, 2.832]
  - [0.92, 2.861]
  - [0.92, 3.027]
  - [-0.451, 2.997]
regions:
  lab:
    polygon:
    - [11.081, 6.028]
    - [10.836, 6.418]
    - [11.481, 6.767]
    - [11.582, 6.017]
  loft:
    box: [-0.939, 6.096, -0.184, 7.005]
  pit:
    circle:
      center: [-1.389, 6.78]
      radius: 0.381
  hall:
    polygon:
    - [9.608, -0.943]
    - [9.103, -0.804]
    - [9.188, -0.437]
    - [9.401, -0.236]
    - [9.839, -0.309]
    - [9.78, -0.656]
  marsh:
    circle:
      center: [2.67, -0.384]
      radius: 0.479
  well:
    box: [-1.249, -1.877, -0.212, -0.377]
  moat:
    box: [-0.213, 6.238, 0.929, 7.099]
  dune:
    box: [3.476, -0.416, 3.94, -0.076]
  reef:
    box: [9.751, 4.58, 10.733, 5.242]
spec: G[0,195.6] !reef & F[51.9,66.9] hall & F[142.5,157.5] hall & F[97.2,112.2] hall & (!dune U[0,217.05]
  marsh) & G[36.75,172.35] F[0,52.2] (loft & !pit) & G[2.85,4.35] F[0,2.1] lab & F[224.7,268.95] G[0,2.55]
  (well | moat)
