# Three stays in one window: within 40 s, dwell 3 s at each of three inspection stations.
#   - F[0,40] G[0,3] a & F[0,40] G[0,3] b & F[0,40] G[0,3] c overlap (Assumption 2 forbids it);
#     the scheduler splits the window so the stays follow each other in an order it picks.
#   - Feasible: the stations are about 3-4 m apart around the start (a tour of ~11 m, ~10 s
#     at the planner's cap of 0.6 x 2 = 1.2 m/s) plus 3 x 3 s of dwell, well inside 40 s.
name: three-stays
workspace: {box: [0, 0, 10, 8]}
tau: 0.1
robot:
  start: [5.0, 1.0, 1.5707963267948966]
  v: [-2, 2]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.15
obstacles:
  - {box: [4.4, 3.4, 5.6, 4.6]}
regions:
  a: {box: [1.2, 1.2, 2.4, 2.4]}
  b: {box: [4.4, 6.0, 5.6, 7.2]}
  c: {box: [7.6, 1.2, 8.8, 2.4]}
spec: "F[0,40] G[0,3] a & F[0,40] G[0,3] b & F[0,40] G[0,3] c"
