# A response: deliver a parcel at the desk within 25 s, and whenever the robot is on the
# wet floor during [0, 30] s it must reach the dryer mat within 6 s after it.
#   - G[0,30] (wet -> F[0,6] dryer) is a response form; it is strengthened to G !wet where that
#     suffices (the wet floor is not on the way), or to a dryer visit after each step on it.
#   - Feasible: the desk is ~7 m away in the open (~6 s at the cap of 0.6 x 2 = 1.2 m/s), and
#     the wet floor lies off to the side, so keeping off it costs nothing.
name: response
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [1.0, 3.0, 0.0]
  v: [-2, 2]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.15
obstacles:
  - {box: [4.6, 2.6, 5.4, 3.4]}
regions:
  desk: {box: [7.8, 2.4, 9.0, 3.6]}
  wet: {box: [3.0, 4.2, 6.0, 5.6]}
  dryer: {box: [6.6, 4.4, 7.6, 5.4]}
spec: "F[0,25] desk & G[0,30] (wet -> F[0,6] dryer)"
