# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_doorpuzzle-2.py: a nine-sided hall (pixel points scaled by 20/532 m,
# y flipped at 281), walls of half-width 0.1 along its sides and seven spokes to an inner
# heptagon; six sectors hold keys k1..k6 (0.6 m boxes), a corridor holds six doors d1..d6
# in a row and the goal behind the last; x0 = the mean of the heptagon's corners,
# tmax = 1000, vmax = 3 (plan()'s default), size 0.22.
#   spec there: AND_i (!D_i U[0,1000] K_i) & G[0,1000] !walls & F[0,1000] goal.
# Changed for a unicycle (theirs: a piecewise-linear path in continuous time, planned by a
# MILP over 28 segments, each segment's L1 length <= vmax x its duration):
#   - vmax (L1) -> v in [-vmax, vmax] (Euclidean, so at least as fast: |dx|+|dy| <= vmax
#     implies |(dx, dy)| <= vmax); omega in [-3, 3] rad/s is our choice (theirs has none),
#     start heading 0; tau = 0.1 s (theirs is continuous time).
#   - their robot size 0.22 -> robot.radius 0.22; their bloat (tracking-error allowance,
#     0.2 here) is not added: our planner follows the unicycle itself and keeps
#     optimizer.margin = 0.05 m off every obstacle and inside every region.
#   - their predicates hold on whole segments (both end points inside a region shrunk by
#     0.1 m, or outside an obstacle grown by bloat + size); ours at every sample and, for
#     obstacles, every segment between samples.  Walls of half-width 0.1 are boxes.
#   - their path ends at t_N <= tmax and nothing is required after it; our horizon runs to
#     the end of the last window (windows are cut at the last sample).
#   - the walls are rotated rectangles (polygons), 0.1 m each side of their centre lines and
#     exactly as long as them; the workspace is the hall's outline (the outer walls' centre
#     lines), so the outer walls also stay obstacles.  K = 10,000 at tau = 0.1.
name: sun-door-puzzle-2
workspace: {polygon: [[2.0677, 5.1504], [3.9098, 8.9098], [7.9323, 9.8496], [11.2782, 7.218], [16.9549, 7.2556], [17.0301, 2.9699], [11.4286, 2.9323], [7.9323, 0.3383], [3.797, 1.2782]]}
tau: 0.1
robot:
  start: [6.869, 5.0591, 0.0]
  v: [-3, 3]
  omega: [-3.0, 3.0]
  radius: 0.22
obstacles:
  - {polygon: [[1.9779, 5.1944], [3.82, 8.9538], [3.9996, 8.8658], [2.1575, 5.1064]]}
  - {polygon: [[3.887, 9.0072], [7.9096, 9.947], [7.9551, 9.7522], [3.9325, 8.8124]]}
  - {polygon: [[7.9942, 9.9282], [11.34, 7.2966], [11.2164, 7.1394], [7.8705, 9.771]]}
  - {polygon: [[11.2775, 7.318], [16.9542, 7.3556], [16.9555, 7.1556], [11.2789, 7.118]]}
  - {polygon: [[17.0549, 7.2574], [17.1301, 2.9717], [16.9301, 2.9682], [16.8549, 7.2539]]}
  - {polygon: [[17.0307, 2.8699], [11.4292, 2.8323], [11.4279, 3.0323], [17.0294, 3.0699]]}
  - {polygon: [[11.4882, 2.852], [7.9919, 0.258], [7.8727, 0.4187], [11.369, 3.0126]]}
  - {polygon: [[7.9102, 0.2408], [3.7748, 1.1807], [3.8192, 1.3757], [7.9545, 0.4359]]}
  - {polygon: [[3.7057, 1.2374], [1.9764, 5.1096], [2.159, 5.1912], [3.8883, 1.319]]}
  - {polygon: [[2.0708, 5.2503], [4.4768, 5.1751], [4.4706, 4.9752], [2.0645, 5.0504]]}
  - {polygon: [[3.9903, 8.969], [5.4565, 6.9766], [5.2954, 6.858], [3.8292, 8.8505]]}
  - {polygon: [[8.0302, 9.8289], [7.5038, 7.3477], [7.3082, 7.3892], [7.8345, 9.8704]]}
  - {polygon: [[11.3241, 7.1292], [9.1437, 6.0014], [9.0518, 6.179], [11.2323, 7.3069]]}
  - {polygon: [[11.389, 2.8405], [8.9454, 3.8931], [9.0245, 4.0768], [11.4681, 3.0242]]}
  - {polygon: [[7.8353, 0.3141], [7.2338, 2.7201], [7.4278, 2.7686], [8.0293, 0.3626]]}
  - {polygon: [[3.7199, 1.3419], [5.3365, 3.2968], [5.4906, 3.1694], [3.8741, 1.2145]]}
regions:
  k1: {box: [8.6286, 7.3316, 9.2286, 7.9316]}
  k2: {box: [5.856, 7.9613, 6.456, 8.5613]}
  k3: {box: [3.6568, 6.2132, 4.2568, 6.8132]}
  k4: {box: [3.638, 3.3842, 4.238, 3.9842]}
  k5: {box: [5.8184, 1.5985, 6.4184, 2.1985]}
  k6: {box: [8.6192, 2.2, 9.2192, 2.8]}
  d1: {box: [12.1288, 2.9323, 12.3288, 7.2556]}
  d2: {box: [12.929, 2.9323, 13.129, 7.2556]}
  d3: {box: [13.7292, 2.9323, 13.9292, 7.2556]}
  d4: {box: [14.5294, 2.9323, 14.7294, 7.2556]}
  d5: {box: [15.3296, 2.9323, 15.5296, 7.2556]}
  d6: {box: [16.1299, 2.9323, 16.3299, 7.2556]}
  goal: {box: [16.33, 4.794, 16.93, 5.394]}
spec: "(!d1 U[0,1000] k1) & (!d2 U[0,1000] k2) & (!d3 U[0,1000] k3) & (!d4 U[0,1000] k4) & (!d5 U[0,1000] k5) & (!d6 U[0,1000] k6) & F[0,1000] goal"
