# A wide hall (30 m x 16 m) for the figures' legends and labels on a wide map: two rows of
# racks, a pillar, a loading bay, a 60 s horizon (K = 600) with six sub-tasks.
#   - reach the dock within [0,15] s and stay on it for 3 s (F G);
#   - avoid the forklift lane until the office is reached within [0,35] s (U);
#   - be at the scanner at some time in [20,45] s;
#   - end the round at the bay within [45,60] s.
name: wide-hall
workspace: {box: [0, 0, 30, 16]}
tau: 0.1
robot:
  start: [2.0, 2.0, 0.0]
  v: [-3, 3]
  omega: [-1.0, 1.0]
  radius: 0.25
obstacles:
  - {box: [6.0, 4.0, 14.0, 5.0]}
  - {box: [6.0, 10.0, 14.0, 11.0]}
  - {box: [18.0, 4.0, 26.0, 5.0]}
  - {box: [18.0, 10.0, 26.0, 11.0]}
  - {circle: {center: [16.0, 7.5], radius: 0.8}}
regions:
  dock: {box: [3.0, 12.5, 5.0, 14.5]}
  lane: {box: [6.0, 6.5, 14.0, 8.5]}
  office: {box: [27.0, 12.5, 29.0, 15.0]}
  scanner: {box: [20.0, 1.0, 22.0, 2.5]}
  bay: {box: [8.0, 1.0, 10.0, 2.5]}
spec: >-
  F[0,15] G[0,3] dock & (!lane U[0,35] office) & F[20,45] scanner & F[45,60] bay
