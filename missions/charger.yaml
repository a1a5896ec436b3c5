# "Be at a charger, or reach one within 10 s", for 40 s: G[0,40] ((c1 | c2) | F[0,10] (c1 | c2)).
#   - A response form G (s | F q) with s = q = c1 | c2: it is strengthened to a patrol of the
#     chargers, G[0,40] F[0,10] (c1 | c2) (each step either on a charger or one within 10 s),
#     or to staying on one, G[0,40] (c1 | c2), whichever plans first.
#   - Feasible: the start is 2 m from c1 (~2 s at the cap of 0.6 x 1.5 = 0.9 m/s), and the
#     chargers are 4 m apart, so any back-and-forth between them keeps one within 10 s.
name: charger
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [3.0, 3.0, 3.141592653589793]
  v: [-1.5, 1.5]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.15
obstacles:
  - {box: [4.4, 0.0, 5.0, 1.8]}
regions:
  c1: {box: [0.4, 2.4, 1.4, 3.4]}
  c2: {box: [5.4, 2.4, 6.4, 3.4]}
spec: "G[0,40] ((c1 | c2) | F[0,10] (c1 | c2))"
