# Scenario 2 of Pan, Fang & Ren (arXiv 2604.24107, §4, eq. 25): non-nested until tasks.
# The paper gives the start x0 = (1, 1, pi/2), the unicycle (eq. 23) with
# U = [-4,4] x [-pi/3,pi/3] and tau = 0.1 s, but no workspace or coordinates; the workspace
# [0,10] x [0,6] is taken from Scenario 1 and the layout is designed to fit the task:
#   - p4 is avoided until p1 is reached within [0,20] s: p4 is a strip between the start and
#     p1, so the robot detours to its right;
#   - p5 is avoided until p2 is reached within [20,40] s: p5 hangs from the top wall between
#     p1 and p2, the way below it is free;
#   - p3 is reached within [0,60] s (bottom right).
# Three obstacles leave corridors of at least 1 m.
name: paper-scenario-2
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  model: unicycle
  start: [1.0, 1.0, 1.5707963267948966]      # (1, 1, pi/2)
  v: [-4, 4]
  omega: [-1.0471975511965976, 1.0471975511965976]
obstacles:
  - {box: [3.0, 0.8, 4.0, 3.2]}
  - {box: [3.2, 4.4, 4.2, 6.0]}
  - {box: [6.4, 1.4, 7.4, 3.4]}
regions:
  p1: {box: [0.8, 4.4, 2.2, 5.6]}
  p2: {box: [8.2, 4.2, 9.5, 5.4]}
  p3: {box: [8.2, 0.5, 9.5, 1.7]}
  p4: {box: [0.0, 2.6, 1.8, 3.3]}
  p5: {box: [5.2, 3.8, 6.2, 6.0]}
spec: "(!p4 U[0,20] p1) & (!p5 U[20,40] p2) & F[0,60] p3"
