# Either-or dwell: within 15 s, dwell 5 s at either of two drop-off points,
# F[0,15] (G[0,5] t1 | G[0,5] t2) -- a disjunction of temporal formulas.
#   - Not a union of regions (that is missions/either-or.yaml): it is strengthened branch by
#     branch, F[0,15] G[0,5] t1 or F[0,15] G[0,5] t2, and the first that plans is solved;
#     branches are tried in order of free-space travel time, so t2 (in the open) goes first.
#   - t1 sits behind a wall (a detour of ~9 m), t2 in the open (~5 m); either fits: 5 m at the
#     planner's cap of 0.6 x 1.5 = 0.9 m/s is ~6 s, plus the 5 s stay, inside 15 + 5 s.
name: either-or-dwell
workspace: {box: [0, 0, 10, 8]}
tau: 0.1
robot:
  start: [5.0, 1.0, 1.5707963267948966]
  v: [-1.5, 1.5]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.15
obstacles:
  - {box: [0.0, 4.0, 3.6, 4.4]}
regions:
  t1: {box: [1.0, 5.8, 2.2, 7.0]}
  t2: {box: [7.6, 5.0, 8.8, 6.2]}
spec: "F[0,15] (G[0,5] t1 | G[0,5] t2)"
