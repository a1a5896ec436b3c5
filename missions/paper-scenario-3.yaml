# Scenario 3 of Pan, Fang & Ren (arXiv 2604.24107, §4, eq. 26): several F G (reach and stay)
# sub-tasks.  The paper gives the start x0 = (1, 1, 0), the unicycle (eq. 23) with
# U = [-4,4] x [-pi/3,pi/3] and tau = 0.1 s, but no workspace or coordinates; the workspace
# [0,10] x [0,6] is taken from Scenario 1 and the layout is designed to fit the task:
#   - reach p1 within [0,10] s and stay there for 5 s;
#   - reach p2 within [0,25] s;
#   - reach p3 within [30,40] s and stay there for 5 s;
#   - reach p4 within [30,50] s.
# Regions are 1.2 m squares, three obstacles leave corridors of at least 1 m.
name: paper-scenario-3
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  model: unicycle
  start: [1.0, 1.0, 0.0]
  v: [-4, 4]
  omega: [-1.0471975511965976, 1.0471975511965976]
obstacles:
  - {box: [4.2, 0.0, 5.0, 2.4]}
  - {box: [2.0, 3.4, 3.0, 4.8]}
  - {box: [6.8, 2.6, 7.6, 4.6]}
regions:
  p1: {box: [2.4, 0.4, 3.6, 1.6]}
  p2: {box: [4.8, 4.2, 6.0, 5.4]}
  p3: {box: [8.2, 4.2, 9.4, 5.4]}
  p4: {box: [8.2, 0.6, 9.4, 1.8]}
spec: "F[0,10] G[0,5] p1 & F[0,25] p2 & F[30,40] G[0,5] p3 & F[30,50] p4"
