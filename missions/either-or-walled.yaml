# Either-or with the near option walled off (issue 22), on a TurtleBot-like robot
# (radius 0.18 m, v in [-0.26, 0.5] m/s): within 30 s, stay 3 s on either charger,
# F[0,30] (G[0,3] charger1 | G[0,3] charger2).
#   - charger1 is 3 m from the start as the crow flies, but behind a partition that runs from
#     the left wall to x = 8.4 m: through the free space it is ~13 m away (26 s at 0.5 m/s,
#     43 s at the planner's cap of 0.6 x 0.5 = 0.3 m/s), so it does not fit in 30 s.
#   - charger2 is in the open, ~4.5 m away (15 s at the cap), and fits with room to spare.
#   - Branches are tried in order of a lower bound on the travel time through the free space
#     (not in spec order, not as the crow flies), each with a fair share of the time left.
#   - Witness: tests/data/walled/either-or-walled.csv (accepted by `stlctl check`).
name: either-or-walled
workspace: {box: [0, 0, 10, 7]}
tau: 0.1
robot:
  start: [2.0, 1.0, 1.5707963267948966]
  v: [-0.26, 0.5]
  omega: [-1.5, 1.5]
  radius: 0.18
obstacles:
  - {box: [0.0, 3.0, 8.4, 3.3]}
regions:
  charger1: {box: [1.5, 3.9, 2.5, 4.9]}
  charger2: {box: [6.0, 1.0, 7.0, 2.0]}
spec: "F[0,30] (G[0,3] charger1 | G[0,3] charger2)"
