# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/narrow_passage.py (NarrowPassage) with the parameters
# of examples/narrow_passage.py: T = 25, x0 = (3, 3.6), |v| <= 1, workspace [0,10]^2 (their
# state bounds; the plot shows [0,12]^2, the fourth obstacle and goal 2 reach past 10).
#   spec there: F[0,T] (G1 | G2) & G[0,T] AND_i !O_i.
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
name: stlpy-narrow-passage
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robot:
  start: [3.0, 3.6, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.0
obstacles:
  - {box: [2.0, 4.0, 5.0, 6.0]}
  - {box: [5.5, 3.8, 9.0, 5.7]}
  - {box: [4.6, 0.5, 8.0, 3.5]}
  - {box: [2.2, 6.4, 4.4, 11.0]}
regions:
  g1: {box: [7.0, 8.0, 8.0, 9.0]}
  g2: {box: [9.5, 1.5, 10.5, 2.5]}
spec: "F[0,25] (g1 | g2)"
