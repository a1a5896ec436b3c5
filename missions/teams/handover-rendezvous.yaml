# Two robots work in their own rooms and hand over at the dock by the door at least every
# 20 s from t = 10 to t = 50 (a repeated rendezvous, G F over two robots), each visiting
# its room's far corner between the handovers.
# Why it is feasible: the planner meets at the dock at 30 s and 50 s (every t in [10, 50]
# has one of them within 20 s).  Each room corner is about 4 m from the dock (7 s at
# 0.6 m/s), leaving 10 s and more of slack in every window; the dock spans the 2 m door,
# room for one robot on each side of it (centres 1.2 m apart or more, 0.6 m needed).
name: handover-rendezvous
version: 2
workspace: {box: [0, 0, 12, 6]}
tau: 0.1
robots:
  r1: {start: [2.0, 3.0, 0.0], v: [-1, 1], omega: [-1, 1], radius: 0.25}
  r2: {start: [10.0, 3.0, 3.141592653589793], v: [-1, 1], omega: [-1, 1], radius: 0.25}
separation: 0.1
obstacles:
  - {box: [5.8, 0.0, 6.2, 2.0]}
  - {box: [5.8, 4.0, 6.2, 6.0]}
regions:
  dock: {box: [4.8, 2.0, 7.2, 4.0]}
  west: {box: [0.5, 0.5, 2.0, 2.0]}
  east: {box: [10.0, 4.0, 11.5, 5.5]}
spec: >-
  G[10,50] F[0,20] (r1.dock & r2.dock) &
  F[5,25] r1.west & F[35,45] r1.west & F[5,25] r2.east & F[35,45] r2.east
