# Regression (issue 13): the until is split by the patrol's end (28 s); the patrol region r0 is
# forbidden until r1 is reached (at 7 s or later), so r1 must be reached in the first piece.
# Planned as G !r0 on that piece (or G[0,33] !r0, the paper's reading) it is infeasible.
name: until-before-patrol
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot: {start: [1, 1, 0], v: [-2, 2], omega: [-1, 1], radius: 0.1}
regions:
  r0: {box: [6, 1, 7, 2]}
  r1: {box: [3, 3, 4, 4]}
spec: "G[9,24] F[0,4] r0 & (!r0 U[7,33] r1)"
