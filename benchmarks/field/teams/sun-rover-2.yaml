# Source: sundw2014/STLPlanning @ 23f9551f63e8 (2022-11-16), run_rover-2.py: the map of run_rover-1.py (../sun-rover.yaml) with N = 2
# rovers at (5.5, 6.5) and (5.5, 4.5), tmax = 8, vmax = 5, tc = td = 10, bloat 0.21, size
# 0.22; each observation spot must be visited by one of the rovers (their `tasks`), and each
# rover keeps the charging and transmitting rules of rover-1.
#   spec there, per rover: G[0,8] (C | F[0,10] C) & G[0,8] (AND_i !O_i | F[0,10] T)
#   & G[0,8] !walls; tasks: AND_i OR_rover F[0,8] O_i; plus pairwise clearance.
# Changed for unicycles: as in ../sun-rover.yaml (vmax 5 -> v in [-5, 5]); the tasks are our
# allocations F[0,8] (r1.o_i | r2.o_i); separation 0.1 beyond the radii.
# Validated only (stlctl validate), not part of the field benchmark (issue 22: team issue).
name: sun-rover-2
version: 2
workspace: {box: [0.05, 0.05, 11.95, 10.95]}
tau: 0.1
robots:
  r1: {start: [5.5, 6.5, 0.0], v: [-5, 5], omega: [-3, 3], radius: 0.22}
  r2: {start: [5.5, 4.5, 0.0], v: [-5, 5], omega: [-3, 3], radius: 0.22}
separation: 0.1
obstacles:
  - {box: [2.95, 3.0, 3.05, 4.0]}
  - {box: [2.95, 7.0, 3.05, 8.0]}
  - {box: [8.95, 3.0, 9.05, 4.0]}
  - {box: [8.95, 7.0, 9.05, 8.0]}
  - {box: [5.95, 2.0, 6.05, 9.0]}
  - {box: [5.0, 1.95, 7.0, 2.05]}
  - {box: [5.0, 8.95, 7.0, 9.05]}
regions:
  o1: {box: [0.8, 0.8, 2.2, 2.2]}
  o2: {box: [0.8, 8.8, 2.2, 10.2]}
  o3: {box: [9.8, 0.8, 11.2, 2.2]}
  o4: {box: [9.8, 8.8, 11.2, 10.2]}
  t1: {box: [0.8, 4.8, 2.2, 6.2]}
  t2: {box: [9.8, 4.8, 11.2, 6.2]}
  c1: {box: [4.0, 4.0, 6.0, 7.0]}
  c2: {box: [6.0, 4.0, 8.0, 7.0]}
spec: "G[0,8] (r1.c1 | r1.c2 | F[0,10] (r1.c1 | r1.c2)) & G[0,8] (!(r1.o1 | r1.o2 | r1.o3 | r1.o4) | F[0,10] (r1.t1 | r1.t2)) & G[0,8] (r2.c1 | r2.c2 | F[0,10] (r2.c1 | r2.c2)) & G[0,8] (!(r2.o1 | r2.o2 | r2.o3 | r2.o4) | F[0,10] (r2.t1 | r2.t2)) & F[0,8] (r1.o1 | r2.o1) & F[0,8] (r1.o2 | r2.o2) & F[0,8] (r1.o3 | r2.o3) & F[0,8] (r1.o4 | r2.o4)"
