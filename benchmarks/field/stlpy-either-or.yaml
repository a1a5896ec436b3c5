# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/either_or.py (EitherOr) with the parameters of
# examples/either_or.py: goal (7,8,8,9), targets (1,2,6,7) and (7,8,4.5,5.5), obstacle
# (3,5,4,6), T = 20, dwell 5, x0 = (2, 2), |v| <= 1, workspace [0,10]^2.
#   spec there: F[0,T-dwell] (G[0,dwell] T1 | G[0,dwell] T2) & G[0,T] !O & F[0,T] G.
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
#   - G[0,5] over stlpy's steps holds at 6 samples (5 s); ours holds for the 5 s continuously.
name: stlpy-either-or
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robot:
  start: [2.0, 2.0, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.0
obstacles:
  - {box: [3.0, 4.0, 5.0, 6.0]}
regions:
  goal: {box: [7.0, 8.0, 8.0, 9.0]}
  t1: {box: [1.0, 6.0, 2.0, 7.0]}
  t2: {box: [7.0, 4.5, 8.0, 5.5]}
spec: "F[0,15] (G[0,5] t1 | G[0,5] t2) & F[0,20] goal"
