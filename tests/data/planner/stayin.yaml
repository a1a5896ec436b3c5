# Regression mission: G[60,..] starts exactly at a breakpoint while a patrol is due (G must be activated first).
name: stayin
workspace: {box: [0, 0, 10, 10]}
tau: 0.05
robot: {start: [5, 5, 0], v: [-1.5, 1.5], omega: [-0.8, 0.8]}
obstacles:
  - {box: [4, 7, 6, 8]}
regions:
  arena: {box: [1, 1, 9, 9]}
  n: {box: [4.5, 8.2, 5.5, 8.8]}
  s: {box: [4.5, 1.5, 5.5, 2.5]}
  e: {box: [7.5, 4.5, 8.5, 5.5]}
  w: {circle: {center: [2, 5], radius: 0.5}}
spec: "G[0,80] arena & F[5,20] n & F[25,40] s & F[45,60] (e | w) & G[60,70] F[0,5] s"
