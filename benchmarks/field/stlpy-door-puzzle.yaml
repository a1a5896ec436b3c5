# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/door_puzzle.py (DoorPuzzle) with the parameters of
# examples/door_puzzle.py: T = 25, N = 2 key-door pairs, x0 = (6, 1), |v| <= 2 (its state
# bounds), workspace [0,15] x [0,10]; geometry as in the class (doors overlap the walls).
#   spec there: AND_i (!D_i U[0,T] K_i) & F[0,T] G & G[0,T] AND_j !O_j.
# Changed for a unicycle (state x, y, theta; stlpy's robot is a 2-D double integrator
# x+ = x + v, v+ = v + u with dt = 1 s):
#   - dt = 1 s -> tau = 0.1 s (1-m steps are too coarse for a unicycle); their T steps are
#     T seconds, so every time bound is kept as written.
#   - their velocity bounds |vx|, |vy| <= 2 per axis -> v in [-2, 2] (the inscribed
#     disc: at most as fast as theirs in every direction, slower on diagonals, where theirs
#     reaches 2 * sqrt(2)); their |u| <= 0.5 acceleration bound has no counterpart (our v
#     may jump); omega in [-3, 3] rad/s is our choice (generous: theirs has no heading).
#   - start heading 0 (theirs has none; start velocity 0 there, no counterpart here).
#   - robustness: their box predicates give the Chebyshev-like max/min of a.y - b over the
#     sides; ours is the Euclidean signed distance (same sign, so the same satisfaction;
#     different magnitudes off the boxes' corners).
#   - discrete vs continuous: stlpy checks the spec only at the T + 1 samples (a straight
#     step between samples may cut an obstacle's corner); ours checks every segment between
#     samples at tau = 0.1 s and keeps a 0.05 m margin (optimizer.margin).
#   - G[0,T] !O over the whole horizon is written as an obstacle (the same meaning here).
#   - until: stlpy's phi U[0,T] psi needs phi at the steps before the switch, ours at the
#     switch too (the same here: keys and doors are disjoint).
name: stlpy-door-puzzle
workspace: {box: [0, 0, 15, 10]}
tau: 0.1
robot:
  start: [6.0, 1.0, 0.0]
  v: [-2, 2]
  omega: [-3.0, 3.0]
  radius: 0.0
obstacles:
  - {box: [8.0, -0.01, 15.01, 4.0]}
  - {box: [8.0, 6.0, 15.01, 10.01]}
  - {box: [3.5, -0.01, 5.0, 2.5]}
  - {box: [-0.01, 4.0, 2.5, 6.0]}
  - {box: [3.5, 7.5, 5.0, 10.01]}
regions:
  goal: {box: [14.1, 4.1, 14.9, 5.9]}
  d1: {box: [12.8, 3.99, 14.0, 6.01]}
  d2: {box: [11.5, 3.99, 12.7, 6.01]}
  k1: {box: [1.0, 1.0, 2.0, 2.0]}
  k2: {box: [1.0, 8.0, 2.0, 9.0]}
spec: "(!d1 U[0,25] k1) & (!d2 U[0,25] k2) & F[0,25] goal"
