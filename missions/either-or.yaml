# Disjunctions and differences inside state formulas (R(phi) computed with shapely):
#   - within [0,20] s visit either charging pad a or b (R(a | b) is a union of two boxes);
#   - within [20,40] s reach the loading bay c outside its wet corner d (R(c & !d) is an
#     L-shaped, non-convex region: c and d overlap on purpose);
#   - during [0,40] s keep out of both hazards, !(h1 | h2).
name: either-or
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [5.0, 0.8, 1.5707963267948966]
  v: [-4, 4]
  omega: [-1.0471975511965976, 1.0471975511965976]
obstacles:
  - {box: [3.0, 2.4, 4.0, 3.6]}
  - {box: [6.0, 2.4, 7.0, 3.6]}
regions:
  a: {box: [0.5, 4.4, 1.7, 5.6]}
  b: {box: [8.3, 4.4, 9.5, 5.6]}
  c: {box: [4.2, 4.2, 5.8, 5.8]}
  d: {box: [5.0, 5.0, 5.8, 5.8]}
  h1: {box: [1.0, 1.2, 2.2, 2.4]}
  h2: {box: [7.8, 1.2, 9.0, 2.4]}
spec: "F[0,20] (a | b) & F[20,40] (c & !d) & G[0,40] !(h1 | h2)"
