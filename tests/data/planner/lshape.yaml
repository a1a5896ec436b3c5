# Regression mission: polygon workspace, circle obstacle, radius 0.2, stay + until with a > 0 + patrol.
name: lshape
workspace: {polygon: [[0,0],[12,0],[12,4],[4,4],[4,10],[0,10]]}
tau: 0.1
robot: {start: [1, 1, 0], v: [-2, 2], omega: [-1, 1], radius: 0.2}
obstacles:
  - {circle: {center: [6, 2], radius: 0.8}}
  - {polygon: [[1.5, 5], [3, 5.5], [2, 7]]}
regions:
  a: {box: [10, 1, 11.5, 3]}
  b: {circle: {center: [2, 9], radius: 0.7}}
  c: {box: [0.5, 3, 3.5, 4.5]}
  home: {box: [0.3, 0.3, 2, 2]}
spec: "F[0,20] G[0,3] a & (!c U[10,40] b) & G[45,60] F[0,5] home"
