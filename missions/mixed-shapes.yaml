# Circles and polygons everywhere: a hexagonal yard (polygon workspace), round rocks and a
# triangular wall as obstacles, a round well to reach and stay at, a round pond to avoid the
# whole time, a pentagonal dock and a round home pad.
#   - reach the well within [0,15] s and stay in it for 3 s;
#   - never enter the pond during [0,45] s;
#   - reach the dock within [15,30] s;
#   - be on the home pad at some time in [35,45] s.
name: mixed-shapes
workspace:
  polygon: [[1, 0], [11, 0], [12, 4], [11, 8], [1, 8], [0, 4]]
tau: 0.1
robot:
  start: [2.0, 4.0, 0.0]
  v: [-3, 3]
  omega: [-1.0471975511965976, 1.0471975511965976]
obstacles:
  - {circle: {center: [4.0, 2.0], radius: 0.8}}
  - {circle: {center: [4.5, 6.0], radius: 0.7}}
  - {polygon: [[7.0, 3.0], [8.5, 4.5], [7.0, 5.2]]}
  - {circle: {center: [9.5, 1.8], radius: 0.6}}
regions:
  well: {circle: {center: [2.6, 6.3], radius: 0.6}}
  pond: {circle: {center: [6.0, 4.0], radius: 0.9}}
  dock: {polygon: [[9.6, 3.4], [10.8, 3.6], [11.0, 4.6], [10.2, 5.2], [9.4, 4.6]]}
  home: {circle: {center: [6.0, 1.0], radius: 0.6}}
spec: "F[0,15] G[0,3] well & G[0,45] !pond & F[15,30] dock & F[35,45] home"
