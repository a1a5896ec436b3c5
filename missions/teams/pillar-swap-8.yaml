# Eight robots swap to the antipodal points of a circle around a pillar.
# Why it is feasible: the straight paths all cross the pillar, but the eight robots can turn
# the whole ring about the pillar's centre: on a circle of radius 3 about (6, 6), robots 45
# degrees apart are 2.3 m apart (0.2 + 0.2 + 0.1 = 0.5 m needed), and the circle clears the
# pillar (radius 1.2) by 1.8 m.  Half a turn (9.4 m) plus the 1.5 m in and out is about
# 12.4 m, 21 s at 0.6 m/s, inside F[0,40]; each then stays 5 s at its goal.
name: pillar-swap-8
version: 2
workspace: {box: [0, 0, 12, 12]}
tau: 0.1
robots:
  r0: {start: [10.5000, 6.0000, 1.570796], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r1: {start: [9.1820, 9.1820, 2.356194], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r2: {start: [6.0000, 10.5000, 3.141593], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r3: {start: [2.8180, 9.1820, -2.356194], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r4: {start: [1.5000, 6.0000, -1.570796], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r5: {start: [2.8180, 2.8180, -0.785398], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r6: {start: [6.0000, 1.5000, -0.000000], v: [-1, 1], omega: [-1, 1], radius: 0.2}
  r7: {start: [9.1820, 2.8180, 0.785398], v: [-1, 1], omega: [-1, 1], radius: 0.2}
separation: 0.1
obstacles:
  - {circle: {center: [6, 6], radius: 1.2}}
regions:
  p0: {box: [10.1000, 5.6000, 10.9000, 6.4000]}
  p1: {box: [8.7820, 8.7820, 9.5820, 9.5820]}
  p2: {box: [5.6000, 10.1000, 6.4000, 10.9000]}
  p3: {box: [2.4180, 8.7820, 3.2180, 9.5820]}
  p4: {box: [1.1000, 5.6000, 1.9000, 6.4000]}
  p5: {box: [2.4180, 2.4180, 3.2180, 3.2180]}
  p6: {box: [5.6000, 1.1000, 6.4000, 1.9000]}
  p7: {box: [8.7820, 2.4180, 9.5820, 3.2180]}
spec: >-
  F[0,40] G[0,5] r0.p4 &
  F[0,40] G[0,5] r1.p5 &
  F[0,40] G[0,5] r2.p6 &
  F[0,40] G[0,5] r3.p7 &
  F[0,40] G[0,5] r4.p0 &
  F[0,40] G[0,5] r5.p1 &
  F[0,40] G[0,5] r6.p2 &
  F[0,40] G[0,5] r7.p3
