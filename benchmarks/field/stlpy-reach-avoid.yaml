# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/reach_avoid.py (ReachAvoid) with the parameters of
# examples/reach_avoid.py: goal (7,8,8,9), obstacle (3,5,4,6), T = 10, x0 = (1, 2).
#   spec there: G[0,T] !O & F[0,T] G.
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
#   - the example adds no state or control bounds at all (only a cost); we use stlpy's usual
#     ones (|v| <= 1, workspace [0,10]^2 as plotted), as in its other examples.
#   - Feasible but tight: around the obstacle's corner (5,4) the path is ~9.0 m (with the
#     margins) in 10 s at v <= 1.
name: stlpy-reach-avoid
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robot:
  start: [1.0, 2.0, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.0
obstacles:
  - {box: [3.0, 4.0, 5.0, 6.0]}
regions:
  goal: {box: [7.0, 8.0, 8.0, 9.0]}
spec: "F[0,10] goal"
