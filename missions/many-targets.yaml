# Many targets, one deadline: visit eight inspection points t1..t8 on a ring around the
# start, and one of the two chargers u1 | u2, all within 45 s.
#   - Every window is [0, 45], so the order is free: the planner picks a short tour (nearest
#     neighbour + 2-opt over travel estimates) and enters the union u1 | u2 at the charger
#     that fits the tour, instead of least-laxity order (arbitrary when the deadlines tie).
#   - Feasible: the ring tour is about 4.5 m out plus 7 x 3.4 m around, ~29 m, about 32 s at
#     the planner's cap of 0.6 x 1.5 = 0.9 m/s; the two obstacles sit inside the ring.
name: many-targets
workspace: {box: [0, 0, 12, 12]}
tau: 0.1
robot:
  start: [6.0, 6.0, 0.0]
  v: [-1.5, 1.5]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.1
obstacles:
  - {box: [7.0, 7.0, 8.0, 8.0]}
  - {box: [3.8, 4.0, 4.6, 5.0]}
regions:
  t1: {box: [9.91, 6.39, 10.91, 7.39]}
  t2: {box: [7.99, 9.25, 8.99, 10.25]}
  t3: {box: [4.61, 9.91, 5.61, 10.91]}
  t4: {box: [1.75, 7.99, 2.75, 8.99]}
  t5: {box: [1.09, 4.61, 2.09, 5.61]}
  t6: {box: [3.01, 1.75, 4.01, 2.75]}
  t7: {box: [6.39, 1.09, 7.39, 2.09]}
  t8: {box: [9.25, 3.01, 10.25, 4.01]}
  u1: {box: [0.3, 5.5, 1.0, 6.5]}
  u2: {box: [10.8, 10.8, 11.6, 11.6]}
spec: "F[0,45] t1 & F[0,45] t2 & F[0,45] t3 & F[0,45] t4 & F[0,45] t5 & F[0,45] t6 & F[0,45] t7 & F[0,45] t8 & F[0,45] (u1 | u2)"
