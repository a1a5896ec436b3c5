# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_wall-1.py: a 10 x 4 m room split at y = 2 by a wall with one 1 m gap
# (x in [4, 5]); four robots at y = 0.5 (x = 2, 4, 6, 8) each reach their own goal box at the
# top (y in [3, 4]) within tmax = 5 s, keeping out of the other robots' goals; vmax = 3.
#   spec there, per robot i: G[0,5] (!walls & AND_(j != i) !goal_j) & F[0,5] goal_i,
#   plus pairwise clearance.
# Changed for unicycles: as in ../sun-*.yaml (vmax 3 (L1) -> v in [-3, 3], omega [-3, 3] our
# choice, start heading towards the goal side, tau 0.1, size 0.22 -> radius 0.22, bloat not
# added, outer walls -> workspace box [0.05, 9.95] x [0.05, 3.95]).  Their mutual clearance
# (segments 2 x bloat x sqrt(2) = 0.57 m apart in L1 terms) -> separation 0.1 beyond the radii
# (0.54 m between centres).
# Validated only (stlctl validate), not part of the field benchmark (issue 22: team issue).
name: sun-wall-1
version: 2
workspace: {box: [0.05, 0.05, 9.95, 3.95]}
tau: 0.1
robots:
  r1: {start: [2.0, 0.5, 1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
  r2: {start: [4.0, 0.5, 1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
  r3: {start: [6.0, 0.5, 1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
  r4: {start: [8.0, 0.5, 1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
separation: 0.1
obstacles:
  - {box: [0.0, 1.95, 4.0, 2.05]}
  - {box: [5.0, 1.95, 10.0, 2.05]}
regions:
  g1: {box: [1.5, 3.0, 2.5, 4.0]}
  g2: {box: [3.5, 3.0, 4.5, 4.0]}
  g3: {box: [5.5, 3.0, 6.5, 4.0]}
  g4: {box: [7.5, 3.0, 8.5, 4.0]}
spec: "F[0,5] r1.g1 & G[0,5] !(r1.g2 | r1.g3 | r1.g4) & F[0,5] r2.g2 & G[0,5] !(r2.g1 | r2.g3 | r2.g4) & F[0,5] r3.g3 & G[0,5] !(r3.g1 | r3.g2 | r3.g4) & F[0,5] r4.g4 & G[0,5] !(r4.g1 | r4.g2 | r4.g3)"
