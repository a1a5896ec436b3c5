# Small feasible mission (in a subfolder: batch searches folders recursively): visit a, then b,
# keeping out of the hazard h all the time.
name: patrol
workspace: {box: [0, 0, 6, 4]}
tau: 0.2
robot:
  start: [3.0, 0.5, 1.5707963267948966]
  v: [-3, 3]
  omega: [-1.0471975511965976, 1.0471975511965976]
regions:
  a: {box: [0.4, 2.6, 1.4, 3.6]}
  b: {box: [4.6, 2.6, 5.6, 3.6]}
  h: {box: [2.6, 2.0, 3.4, 2.8]}
spec: "F[0,4] a & F[4,10] b & G[0,10] !h"
