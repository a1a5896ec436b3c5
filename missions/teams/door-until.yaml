# A cleaning robot (r1) must keep out of the doorway until the delivery robot (r2) has
# reached the west room through it (an until across robots), then clean the east room.
# Why it is feasible: r2 drives about 8 m west through the 1 m door (13 s at 0.6 m/s, well
# inside U[0,40]); r1 waits in the west room's north, clear of the doorway region (x in
# [5, 7]) and of r2's path, then crosses once r2 is through (8 m) and reaches the east room
# well before 60 s.
name: door-until
version: 2
workspace: {box: [0, 0, 12, 6]}
tau: 0.1
robots:
  r1: {start: [2.0, 5.0, 0.0], v: [-1, 1], omega: [-1, 1], radius: 0.25}
  r2: {start: [10.0, 3.0, 3.141592653589793], v: [-1, 1], omega: [-1, 1], radius: 0.25}
separation: 0.1
obstacles:
  - {box: [5.8, 0.0, 6.2, 2.5]}
  - {box: [5.8, 3.5, 6.2, 6.0]}
regions:
  door: {box: [5.0, 2.0, 7.0, 4.0]}
  west: {box: [1.0, 1.0, 3.0, 3.0]}
  east: {box: [9.0, 2.0, 11.0, 4.0]}
spec: "(!r1.door U[0,40] r2.west) & F[30,60] G[0,3] r1.east"
