# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_doorpuzzle-1.py: an 8 x 8 m room (walls of half-width 0.1), five inner
# walls, five doors d1..d5 (each fills a gap of a wall) and their keys k1..k5 (1.1 m boxes),
# goal (0.5..1.5, 6.5..7.5); x0 = (4.5, 2), tmax = 30, vmax = 3, size 0.22.
#   spec there: AND_i (!D_i U[0,30] K_i) & G[0,30] !walls & F[0,30] goal.
#   The keys form a chain: k1 opens d1 (to k3), k3 opens d3 ... the goal is behind d5.
# Changed for a unicycle (theirs: a piecewise-linear path in continuous time, planned by a
# MILP over 26 segments, each segment's L1 length <= vmax x its duration):
#   - vmax (L1) -> v in [-vmax, vmax] (Euclidean, so at least as fast: |dx|+|dy| <= vmax
#     implies |(dx, dy)| <= vmax); omega in [-3, 3] rad/s is our choice (theirs has none),
#     start heading 0; tau = 0.1 s (theirs is continuous time).
#   - their robot size 0.22 -> robot.radius 0.22; their bloat (tracking-error allowance,
#     0.18 here) is not added: our planner follows the unicycle itself and keeps
#     optimizer.margin = 0.05 m off every obstacle and inside every region.
#   - their predicates hold on whole segments (both end points inside a region shrunk by
#     0.1 m, or outside an obstacle grown by bloat + size); ours at every sample and, for
#     obstacles, every segment between samples.  Walls of half-width 0.1 are boxes.
#   - their path ends at t_N <= tmax and nothing is required after it; our horizon runs to
#     the end of the last window (windows are cut at the last sample).
#   - the outer walls -> workspace box [0.1, 7.9]^2; inner walls are obstacles.
#   - a door: theirs keeps the robot's square footprint (grown by bloat) out of the door
#     box; ours keeps the centre out.  A door box fills its gap across the wall's thickness,
#     so passing the gap still means entering the door either way.
#   - until: ours needs !door also at the instant the key is reached (disjoint: no change).
#   - Feasible as translated, but tight: a stop-and-turn witness (reversing where that turns
#     less) finishes at 29.7 s of 30 (benchmarks/test_bench_field.py, WITNESSES).
name: sun-door-puzzle-1
workspace: {box: [0.1, 0.1, 7.9, 7.9]}
tau: 0.1
robot:
  start: [4.5, 2.0, 0.0]
  v: [-3, 3]
  omega: [-3.0, 3.0]
  radius: 0.22
obstacles:
  - {box: [0.0, 5.9, 7.0, 6.1]}
  - {box: [1.9, 1.0, 2.1, 4.0]}
  - {box: [2.0, 3.9, 4.0, 4.1]}
  - {box: [3.9, 4.0, 4.1, 6.0]}
  - {box: [5.9, 0.0, 6.1, 5.0]}
regions:
  k1: {box: [4.45, 0.45, 5.55, 1.55]}
  k2: {box: [2.45, 2.45, 3.55, 3.55]}
  k3: {box: [0.45, 0.45, 1.55, 1.55]}
  k4: {box: [6.45, 0.45, 7.55, 1.55]}
  k5: {box: [2.45, 4.45, 3.55, 5.55]}
  d1: {box: [1.9, 0.0, 2.1, 1.0]}
  d2: {box: [5.9, 5.0, 6.1, 6.0]}
  d3: {box: [6.0, 1.9, 8.0, 2.1]}
  d4: {box: [0.0, 3.9, 2.0, 4.1]}
  d5: {box: [7.0, 5.9, 8.0, 6.1]}
  goal: {box: [0.5, 6.5, 1.5, 7.5]}
spec: "(!d1 U[0,30] k1) & (!d2 U[0,30] k2) & (!d3 U[0,30] k3) & (!d4 U[0,30] k4) & (!d5 U[0,30] k5) & F[0,30] goal"
