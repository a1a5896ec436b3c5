# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/random_multitarget.py (RandomMultitarget) with the
# parameters of examples/multitarget.py: 1 obstacle, 5 groups of 2 targets, T = 25, seed = 0
# (numpy's legacy np.random.seed(0) + uniform(0, 9), drawn in their order: obstacles 2 x 2,
# targets 1 x 1), x0 = (5, 2), |v| <= 1, workspace [0,10]^2.
#   spec there: AND_i (OR_j F[0,T] T_i^j) & G[0,T] !O; groups are g1..g5, a/b the two targets.
# Changed for a unicycle (state x, y, theta; stlpy's robot is a 2-D double integrator
# x+ = x + v, v+ = v + u with dt = 1 s):
#   - dt = 1 s -> tau = 0.1 s (1-m steps are too coarse for a unicycle); their T steps are
#     T seconds, so every time bound is kept as written.
#   - their velocity bounds |vx|, |vy| <= 1 per axis -> v in [-1, 1] (the inscribed
#     disc: at most as fast as theirs in every direction, slower on diagonals, where theirs
#     reaches 1 * sqrt(2)); their |u| <= 0.5 acceleration bound has no counterpart (our v
#     may jump); omega in [-3, 3] rad/s is our choice (generous: theirs has no heading).
#   - start heading 0 (theirs has none; start velocity 0 there, no counterpart here).
#   - robustness: their box predicates give the Chebyshev-like max/min of a.y - b over the
#     sides; ours is the Euclidean signed distance (same sign, so the same satisfaction;
#     different magnitudes off the boxes' corners).
#   - discrete vs continuous: stlpy checks the spec only at the T + 1 samples (a straight
#     step between samples may cut an obstacle's corner); ours checks every segment between
#     samples at tau = 0.1 s and keeps a 0.05 m margin (optimizer.margin).
#   - G[0,T] !O over the whole horizon is written as an obstacle (the same meaning here).
name: stlpy-multitarget
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robot:
  start: [5.0, 2.0, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.0
obstacles:
  - {box: [4.9393, 6.4367, 6.9393, 8.4367]}
regions:
  g1a: {box: [5.4249, 4.9039, 6.4249, 5.9039]}
  g1b: {box: [3.8129, 5.813, 4.8129, 6.813]}
  g2a: {box: [3.9383, 8.026, 4.9383, 9.026]}
  g2b: {box: [8.673, 3.451, 9.673, 4.451]}
  g3a: {box: [7.1255, 4.7601, 8.1255, 5.7601]}
  g3b: {box: [5.1124, 8.3304, 6.1124, 9.3304]}
  g4a: {box: [0.6393, 0.7842, 1.6393, 1.7842]}
  g4b: {box: [0.182, 7.4936, 1.182, 8.4936]}
  g5a: {box: [7.0034, 7.8301, 8.0034, 8.8301]}
  g5b: {box: [8.8076, 7.1924, 9.8076, 8.1924]}
spec: "(F[0,25] g1a | F[0,25] g1b) & (F[0,25] g2a | F[0,25] g2b) & (F[0,25] g3a | F[0,25] g3b) & (F[0,25] g4a | F[0,25] g4b) & (F[0,25] g5a | F[0,25] g5b)"
