# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_stlcg-1.py: box room [-1.5,1.5]^2 (walls of half-width 0.05),
# x0 = (-1, -1), hard goal: the path ends at (1, 1); tmax = 15, vmax = 1, size 0.055.
#   spec there: F[0,15] G[0,5] B2 & F[0,15] G[0,5] B3 & G[0,15] !C (B1 is drawn, not used).
# Changed for a unicycle (theirs: a piecewise-linear path in continuous time, planned by a
# MILP over 9 segments, each segment's L1 length <= vmax x its duration):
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
#   - the room's walls are the workspace box [-1.45, 1.45]^2 (their inner faces); C is the
#     obstacle (G[0,15] !C over the whole horizon).
#   - their hard goal (the last point is (1, 1)) -> G[15,15] goal with goal a 0.2 m box about
#     (1, 1); the robot may wait there (theirs ends its path).  (1, 1) lies in neither B2 nor B3,
#     so both stays must end by t_N <= 15: F[0,15] G[0,5] there is F[0,10] G[0,5] here.
#   - two stays of 5 s each, one after the other, plus ~3 m of travel: ~13 s of 15 s at v = 1.
name: sun-stlcg-1
workspace: {box: [-1.45, -1.45, 1.45, 1.45]}
tau: 0.1
robot:
  start: [-1.0, -1.0, 0.0]
  v: [-1, 1]
  omega: [-3.0, 3.0]
  radius: 0.055
obstacles:
  - {box: [-0.4, -0.4, 0.4, 0.4]}
regions:
  b2: {box: [0.0, -1.0, 0.9, -0.5]}
  b3: {box: [0.2, 0.8, 0.7, 1.2]}
  goal: {box: [0.9, 0.9, 1.1, 1.1]}
spec: "F[0,10] G[0,5] b2 & F[0,10] G[0,5] b3 & G[15,15] goal"
