# The corridor of corridor-crossing.yaml with the person revealed only within the robot's
# sensing range (3 m from the robot's centre to the person's edge): the mission of
# `stlctl simulate`, which starts without the person and replans when they come into range.
#
# `stlctl solve` is offline: the file says where the person goes, so it plans around them
# as for a known obstacle (revealed matters only to simulate), and `stlctl check` of its
# output, which judges every moving obstacle, accepts it.
name: corridor-person
workspace: {box: [0, 0, 16, 6]}
tau: 0.1
robot:
  start: [1.0, 3.0, 0.0]
  v: [-2, 2]
  omega: [-1.5, 1.5]
  radius: 0.2
  sensing: 3.0
obstacles:
  - {box: [5.0, 0.0, 7.4, 2.0]}
  - {box: [8.6, 0.0, 11.0, 2.0]}
  - {box: [5.0, 4.0, 7.4, 6.0]}
  - {box: [8.6, 4.0, 11.0, 6.0]}
moving_obstacles:
  - name: person
    radius: 0.3
    start: [8.0, 0.5]
    velocity: [0.0, 0.42]
    revealed: true
regions:
  goal: {box: [13.5, 2.0, 15.0, 4.0]}
spec: "F[0,20] G[0,2] goal"
