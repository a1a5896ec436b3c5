# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_wall-2.py: the room of wall-1; robots at (2, 0.5), (8, 0.5), (2, 3.5),
# (8, 3.5) swap sides through the one 1 m gap: r1, r2 to the top boxes above their starts,
# r3, r4 to the bottom ones below theirs, within tmax = 6 s; vmax = 3.
#   spec there, per robot i: G[0,6] !walls & F[0,6] goal_i, plus pairwise clearance.
# Changed for unicycles: as in ../sun-*.yaml (vmax 3 (L1) -> v in [-3, 3], omega [-3, 3] our
# choice, start heading towards the goal side, tau 0.1, size 0.22 -> radius 0.22, bloat not
# added, outer walls -> workspace box [0.05, 9.95] x [0.05, 3.95]).  Their mutual clearance
# (segments 2 x bloat x sqrt(2) = 0.57 m apart in L1 terms) -> separation 0.1 beyond the radii
# (0.54 m between centres).
#   - r3's and r4's goal boxes (y in [0, 1]) reach below the workspace's 0.05 (the wall's face).
# Validated only (stlctl validate), not part of the field benchmark (issue 22: team issue).
name: sun-wall-2
version: 2
workspace: {box: [0.05, 0.05, 9.95, 3.95]}
tau: 0.1
robots:
  r1: {start: [2.0, 0.5, 1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
  r2: {start: [8.0, 0.5, 1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
  r3: {start: [2.0, 3.5, -1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
  r4: {start: [8.0, 3.5, -1.5708], v: [-3, 3], omega: [-3, 3], radius: 0.22}
separation: 0.1
obstacles:
  - {box: [0.0, 1.95, 4.0, 2.05]}
  - {box: [5.0, 1.95, 10.0, 2.05]}
regions:
  g1: {box: [1.5, 3.0, 2.5, 4.0]}
  g2: {box: [7.5, 3.0, 8.5, 4.0]}
  g3: {box: [1.5, 0.0, 2.5, 1.0]}
  g4: {box: [7.5, 0.0, 8.5, 1.0]}
spec: "F[0,6] r1.g1 & F[0,6] r2.g2 & F[0,6] r3.g3 & F[0,6] r4.g4"
