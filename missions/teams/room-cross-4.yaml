# Four robots cross an empty room to the opposite corners.
# Why it is feasible: the straight diagonals all meet at the centre, but the four robots can
# turn the whole square about the centre (a roundabout): on a circle of radius 3 about
# (5, 5), robots 90 degrees apart are 4.2 m apart, far more than 0.3 + 0.3 + 0.1 = 0.7 m.
# In to radius 3 (2 m), half a turn (9.4 m) and out (2 m) is about 13.4 m per robot, 22 s at
# 0.6 m/s, inside F[0,30]; each then stays 5 s in its corner.
name: room-cross-4
version: 2
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robots:
  r1: {start: [1.5, 1.5, 0.7853981633974483], v: [-1, 1], omega: [-1, 1], radius: 0.3}
  r2: {start: [8.5, 1.5, 2.356194490192345], v: [-1, 1], omega: [-1, 1], radius: 0.3}
  r3: {start: [8.5, 8.5, -2.356194490192345], v: [-1, 1], omega: [-1, 1], radius: 0.3}
  r4: {start: [1.5, 8.5, -0.7853981633974483], v: [-1, 1], omega: [-1, 1], radius: 0.3}
separation: 0.1
regions:
  sw: {box: [0.8, 0.8, 2.2, 2.2]}
  se: {box: [7.8, 0.8, 9.2, 2.2]}
  ne: {box: [7.8, 7.8, 9.2, 9.2]}
  nw: {box: [0.8, 7.8, 2.2, 9.2]}
spec: >-
  F[0,30] G[0,5] r1.ne & F[0,30] G[0,5] r2.nw & F[0,30] G[0,5] r3.sw & F[0,30] G[0,5] r4.se
