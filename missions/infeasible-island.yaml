# Infeasible, proved at once (reason "unreachable", with a certificate in report.json): the treasure is on an island.
#   - Four obstacles wall off the box [8, 4] x [11, 7]; the treasure lies inside it, so the
#     free space (obstacles grown by radius + margin) has two connected parts and the start
#     is in the other one.
#   - The rock is also fenced off: the moat ring m1 | m2 | m3 | m4 around it is forbidden by
#     G[0,30] over the whole window, so the rock is unreachable too (the treasure is named
#     first).
name: infeasible-island
workspace: {box: [0, 0, 14, 10]}
tau: 0.1
robot:
  start: [1.0, 1.0, 0.0]
  v: [-2, 2]
  omega: [-1.0, 1.0]
  radius: 0.15
obstacles:
  - {box: [7.6, 3.6, 11.4, 4.0]}
  - {box: [7.6, 7.0, 11.4, 7.4]}
  - {box: [7.6, 3.6, 8.0, 7.4]}
  - {box: [11.0, 3.6, 11.4, 7.4]}
regions:
  treasure: {box: [9.0, 5.0, 10.0, 6.0]}
  m1: {box: [1.0, 5.0, 6.0, 6.0]}
  m2: {box: [1.0, 8.5, 6.0, 9.5]}
  m3: {box: [1.0, 5.0, 2.0, 9.5]}
  m4: {box: [5.0, 5.0, 6.0, 9.5]}
  rock: {box: [3.0, 6.8, 4.0, 7.6]}
expect: infeasible  # batch/CI: a run that proves it passes
spec: "F[0,30] treasure & G[0,30] !(m1 | m2 | m3 | m4) & F[0,30] rock"
