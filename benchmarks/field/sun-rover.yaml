# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_rover-1.py: a 12 x 11 m room (walls of half-width 0.05) with seven
# inner walls; four observation spots o1..o4, two transmitters t1, t2, two charging
# stations c1, c2 (they straddle the middle wall at x = 6); x0 = (5.5, 6.5), tmax = 30,
# vmax = 3, tc = td = 10, size 0.22 (plan()'s default 0.11 x 4 / 2).
#   spec there: G[0,30] (C | F[0,10] C) & AND_i F[0,30] O_i
#               & G[0,30] (AND_i !O_i | F[0,10] T) & G[0,30] !walls,  C = c1 | c2, T = t1 | t2.
# Changed for a unicycle (theirs: a piecewise-linear path in continuous time, planned by a
# MILP over 20 segments, each segment's L1 length <= vmax x its duration):
#   - vmax (L1) -> v in [-vmax, vmax] (Euclidean, so at least as fast: |dx|+|dy| <= vmax
#     implies |(dx, dy)| <= vmax); omega in [-3, 3] rad/s is our choice (theirs has none),
#     start heading 0; tau = 0.1 s (theirs is continuous time).
#   - their robot size 0.22 -> robot.radius 0.22; their bloat (tracking-error allowance,
#     0.2 here) is not added: our planner follows the unicycle itself and keeps
#     optimizer.margin = 0.05 m off every obstacle and inside every region.
#   - their predicates hold on whole segments (both end points inside a region shrunk by
#     0.1 m, or outside an obstacle grown by bloat + size); ours at every sample and, for
#     obstacles, every segment between samples.  Walls of half-width 0.05 are boxes.
#   - their path ends at t_N <= tmax and nothing is required after it; our horizon runs to
#     the end of the last window (windows are cut at the last sample).
#   - the outer walls -> workspace box [0.05, 11.95] x [0.05, 10.95]; the inner walls are
#     obstacles.  The formula is kept as written (our G[0,30] F[0,10] runs to 40 s, where
#     theirs stops at t_N <= 30: a little stronger here).
#   - Feasible: a stop-and-turn witness is done by 22 s and waits in c2 to 40 s
#     (benchmarks/test_bench_field.py, WITNESSES).
name: sun-rover
workspace: {box: [0.05, 0.05, 11.95, 10.95]}
tau: 0.1
robot:
  start: [5.5, 6.5, 0.0]
  v: [-3, 3]
  omega: [-3.0, 3.0]
  radius: 0.22
obstacles:
  - {box: [2.95, 3.0, 3.05, 4.0]}
  - {box: [2.95, 7.0, 3.05, 8.0]}
  - {box: [8.95, 3.0, 9.05, 4.0]}
  - {box: [8.95, 7.0, 9.05, 8.0]}
  - {box: [5.95, 2.0, 6.05, 9.0]}
  - {box: [5.0, 1.95, 7.0, 2.05]}
  - {box: [5.0, 8.95, 7.0, 9.05]}
regions:
  o1: {box: [0.8, 0.8, 2.2, 2.2]}
  o2: {box: [0.8, 8.8, 2.2, 10.2]}
  o3: {box: [9.8, 0.8, 11.2, 2.2]}
  o4: {box: [9.8, 8.8, 11.2, 10.2]}
  t1: {box: [0.8, 4.8, 2.2, 6.2]}
  t2: {box: [9.8, 4.8, 11.2, 6.2]}
  c1: {box: [4.0, 4.0, 6.0, 7.0]}
  c2: {box: [6.0, 4.0, 8.0, 7.0]}
spec: "G[0,30] (c1 | c2 | F[0,10] (c1 | c2)) & F[0,30] o1 & F[0,30] o2 & F[0,30] o3 & F[0,30] o4 & G[0,30] (!(o1 | o2 | o3 | o4) | F[0,10] (t1 | t2))"
