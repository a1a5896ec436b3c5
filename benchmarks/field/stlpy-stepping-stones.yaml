# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/stepping_stones.py (SteppingStones) with the parameters
# of examples/stepping_stones.py: 15 stones, T = 15, seed = 1 (np.random.seed(1), uniform(0, 9)
# in their order), the target is the last stone (s15), x0 = (2, 1.3), |v| <= 1, workspace
# [0,10]^2.
#   spec there: G[0,T] OR_i S_i & F[0,T] S_N.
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
#   - INFEASIBLE in continuous time, by construction of the source: the stones' union has 8
#     connected pieces; the start's piece (s3, s10, s14) does not touch the target's piece
#     (s11, s13).  stlpy's discrete semantics lets the robot jump between stones from one
#     1-s sample to the next; ours must stay on a stone at every instant.  The right answer
#     here is "infeasible (unreachable)", and the benchmark expects it.
name: stlpy-stepping-stones
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robot:
  start: [2.0, 1.3, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.0
regions:
  s1: {box: [3.7532, 6.4829, 4.7532, 7.4829]}
  s2: {box: [0.001, 2.721, 1.001, 3.721]}
  s3: {box: [1.3208, 0.831, 2.3208, 1.831]}
  s4: {box: [1.6763, 3.11, 2.6763, 4.11]}
  s5: {box: [3.5709, 4.8494, 4.5709, 5.8494]}
  s6: {box: [3.7728, 6.167, 4.7728, 7.167]}
  s7: {box: [1.8401, 7.9031, 2.8401, 8.9031]}
  s8: {box: [0.2465, 6.0342, 1.2465, 7.0342]}
  s9: {box: [3.7557, 5.0282, 4.7557, 6.0282]}
  s10: {box: [1.2635, 1.7829, 2.2635, 2.7829]}
  s11: {box: [7.2067, 8.7144, 8.2067, 9.7144]}
  s12: {box: [2.8208, 6.2309, 3.8208, 7.2309]}
  s13: {box: [7.8875, 8.0515, 8.8875, 9.0515]}
  s14: {box: [0.7654, 0.3515, 1.7654, 1.3515]}
  s15: {box: [1.5285, 7.9033, 2.5285, 8.9033]}
spec: "G[0,15] (s1 | s2 | s3 | s4 | s5 | s6 | s7 | s8 | s9 | s10 | s11 | s12 | s13 | s14 | s15) & F[0,15] s15"
