# A larger map (20 m x 12 m) with a longer horizon (120 s, K = 1200): two halls joined by a
# single 1.2 m door in the middle wall (the narrow passage), shelves in both halls.
#   - patrol: during [0,30] s visit the inspection point at least every 15 s (G F);
#   - avoid the restricted zone until the pick-up station is reached within [0,60] s (U);
#     the pick-up station is in the east hall, so the robot must take the door;
#   - stay: reach the charger within [60,80] s and stay on it for 10 s (F G);
#   - be at the exit, back in the west hall, at some time in [100,120] s.
name: warehouse-large
workspace: {box: [0, 0, 20, 12]}
tau: 0.1
robot:
  start: [1.5, 1.5, 0.0]
  v: [-4, 4]
  omega: [-1.0471975511965976, 1.0471975511965976]
obstacles:
  # the middle wall with a 1.2 m door at y in [5.4, 6.6]
  - {box: [9.6, 0.0, 10.4, 5.4]}
  - {box: [9.6, 6.6, 10.4, 12.0]}
  # west hall shelves (aisles 1.6 m)
  - {box: [2.5, 3.0, 7.5, 3.8]}
  - {box: [2.5, 8.2, 7.5, 9.0]}
  # east hall shelves
  - {box: [12.5, 2.5, 13.3, 9.5]}
  - {box: [15.5, 2.5, 16.3, 9.5]}
regions:
  inspect: {box: [4.0, 5.2, 5.4, 6.6]}
  restricted: {box: [11.0, 10.0, 19.0, 11.5]}
  pickup: {box: [17.5, 5.2, 19.0, 6.8]}
  charger: {box: [13.8, 0.5, 15.0, 1.7]}
  exit: {box: [0.4, 10.2, 1.8, 11.6]}
spec: >-
  G[0,30] F[0,15] inspect & (!restricted U[0,60] pickup) & F[60,80] G[0,10] charger &
  F[100,120] exit
planner: {time_limit: 120}
