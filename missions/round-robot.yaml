# A robot with a footprint: radius 0.3 m, so every obstacle grows by 0.3 m and corridors are
# at least 1.4 m wide between obstacles (0.8 m left for the centre).  Slower limits than the
# paper: v in [-2, 2] m/s, omega in [-1, 1] rad/s.
#   - avoid the wet floor until the goal is reached within [0,25] s;
#   - then be back at the base at some time in [30,50] s.
name: round-robot
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [1.0, 3.0, 0.0]
  v: [-2, 2]
  omega: [-1, 1]
  radius: 0.3
obstacles:
  - {box: [2.5, 0.0, 3.5, 2.3]}
  - {box: [2.5, 3.7, 3.5, 6.0]}
  - {circle: {center: [6.5, 3.0], radius: 0.8}}
regions:
  wet: {box: [4.4, 4.2, 5.6, 6.0]}
  goal: {box: [8.4, 4.2, 9.6, 5.4]}
  base: {box: [0.4, 0.4, 1.6, 1.6]}
spec: "(!wet U[0,25] goal) & F[30,50] base"
optimizer: {margin: 0.05}
