# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_stlcg-2.py: the room of stlcg-1, x0 = (-1, -1), hard goal (1, 1),
# tmax = 10, vmax = 1, size 0.055.
#   spec there: F[0,10] G[0,5] B1 & G[0,10] !B3 & G[0,10] !C (one stay of 5 s; B2 drawn, unused).
# Changed for a unicycle (theirs: a piecewise-linear path in continuous time, planned by a
# MILP over 7 segments, each segment's L1 length <= vmax x its duration):
#   - vmax (L1) -> v in [-vmax, vmax] (Euclidean, so at least as fast: |dx|+|dy| <= vmax
#     implies |(dx, dy)| <= vmax); omega in [-3, 3] rad/s is our choice (theirs has none),
#     start heading 0; tau = 0.1 s (theirs is continuous time).
#   - their robot size 0.055 -> robot.radius 0.055; their bloat (tracking-error allowance,
#     0.05 here) is not added: our planner follows the unicycle itself and keeps
#     optimizer.margin = 0.05 m off every obstacle and inside every region.
#   - their predicates hold on whole segments (both end points inside a region shrunk by
#     0.1 m, or outside an obstacle grown by bloat + size); ours at every sample and, for
#     obstacles, every segment between samples.  Walls of half-width 0.05 are boxes.
#   - their path ends at t_N <= tmax and nothing is required after it; our horizon runs to
#     the end of the last window (windows are cut at the last sample).
#   - walls -> workspace box [-1.45, 1.45]^2; B3 and C are obstacles (avoided over the whole
#     horizon).  The way from B1 to (1, 1) passes between C and B3: a gap of 0.4 m, 0.19 m for
#     the robot's centre after radius and margin.
#   - hard goal -> G[10,10] goal (0.2 m box about (1, 1)); (1, 1) is not in B1, so the stay must
#     end by t_N <= 10: F[0,10] G[0,5] there is F[0,5] G[0,5] here.
#   - ~0.8 m to B1, 5 s there, ~2.4 m to the goal: ~8.2 s of 10 s at v = 1.
name: sun-stlcg-2
workspace: {box: [-1.45, -1.45, 1.45, 1.45]}
tau: 0.1
robot:
  start: [-1.0, -1.0, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.055
obstacles:
  - {box: [-0.4, -0.4, 0.4, 0.4]}
  - {box: [0.2, 0.8, 0.7, 1.2]}
regions:
  b1: {box: [-1.0, -0.25, -0.7, 0.5]}
  goal: {box: [0.9, 0.9, 1.1, 1.1]}
spec: "F[0,5] G[0,5] b1 & G[10,10] goal"
