# Three robots and a corridor only one fits through at a time (issue 23, written as a new user
# would): r1 and r2 swap rooms, r2 or r3 inspects the west room's south-west corner by 30 s,
# and r1 and r3 meet in the corridor some time in [40, 90].
# Why it is feasible: the corridor (x in [5, 9]) is 0.8 m wide, so a robot of radius 0.2
# keeps its centre in y in [2.35, 2.65] (with the 0.05 margin): two side by side need
# 0.2 + 0.2 + 0.1 = 0.5 m between centres, which does not fit, so the swap is one after the
# other.  r1 crosses first (out of the corridor at 8.4 s, in the east room at 10.7 s, at
# 0.9 m/s) while r2 steps north of the corridor's east mouth (to (10.5, 4)); r2 enters the
# corridor at 17 s and is in the west room at 24 s.  r3 is in the corner at 5 s.  After 40 s
# r1 comes back 4 m from the east and r3 5.9 m from the corner: both are in the 1.6 m long
# meet box (x 7.5 and 6.5, 1 m apart) by 49 s and stay.  tests/data/teams/witness.py writes
# this route (tests/data/teams/corridor-3.csv), which stlctl check accepts.
name: corridor-3
version: 2
workspace: {box: [0, 0, 14, 5]}
tau: 0.1
robots:
  r1: {start: [1.5, 2.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.2}
  r2: {start: [12.5, 2.5, 3.141592653589793], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.2}
  r3: {start: [3.5, 4.2, 3.141592653589793], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.2}
separation: 0.1
obstacles:
  - {box: [5.0, 0.0, 9.0, 2.1]}
  - {box: [5.0, 2.9, 9.0, 5.0]}
regions:
  west: {box: [1.0, 1.5, 3.0, 3.5]}
  east: {box: [11.0, 1.5, 13.0, 3.5]}
  inspect: {box: [0.5, 0.3, 1.5, 1.3]}
  meet: {box: [6.2, 2.1, 7.8, 2.9]}
spec: >-
  F[0,40] r1.east & F[0,40] r2.west &
  F[0,30] (r2.inspect | r3.inspect) &
  F[40,90] (r1.meet & r3.meet)
