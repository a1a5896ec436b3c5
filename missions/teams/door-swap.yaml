# Two robots swap sides through a door that only one of them fits through at a time.
# Why it is feasible: the wall at x = 6 has a 1 m door (y in [2.5, 3.5]).  A robot of radius
# 0.25 (+ margin 0.05) keeps its centre 0.3 m from the door posts, so centres in the door lie
# in y in [2.8, 3.2]: two robots side by side need 0.25 + 0.25 + 0.1 = 0.6 m between centres,
# which does not fit, so they must pass one after the other.  r1 needs about 8 m (13 s at 0.6
# m/s) to reach the east room; r2 steps aside north-east of the door (y ~ 5) while r1 comes
# through, then crosses (8 m, 13 s): both are in place well before t = 35 and stay 5 s.
name: door-swap
version: 2
workspace: {box: [0, 0, 12, 6]}
tau: 0.1
robots:
  r1: {start: [2.0, 3.0, 0.0], v: [-1, 1], omega: [-1, 1], radius: 0.25}
  r2: {start: [10.0, 3.0, 3.141592653589793], v: [-1, 1], omega: [-1, 1], radius: 0.25}
separation: 0.1
obstacles:
  - {box: [5.8, 0.0, 6.2, 2.5]}
  - {box: [5.8, 3.5, 6.2, 6.0]}
regions:
  west: {box: [1.0, 2.0, 3.0, 4.0]}
  east: {box: [9.0, 2.0, 11.0, 4.0]}
spec: "F[10,35] G[0,5] r1.east & F[10,35] G[0,5] r2.west"
