# A stay inside a patrol window: for 40 s check in at the base at least every 12 s, and at
# some time in [8, 24] s hold still 4 s on the scale.
#   - F[8,24] G[0,4] scale lies inside the window of G[0,40] F[0,12] base (Assumption 2
#     forbids it); the scheduler places the patrol's visits to the base around the stay.
#   - Feasible: base and scale are ~3 m apart (~3 s at the cap of 0.6 x 2 = 1.2 m/s): base,
#     scale for 4 s, back to base is under 12 s, and the rest is back and forth at will.
name: stay-in-patrol
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [2.0, 3.0, 0.0]
  v: [-2, 2]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.15
obstacles:
  - {box: [4.6, 0.0, 5.4, 1.6]}
regions:
  base: {box: [1.4, 2.4, 2.6, 3.6]}
  scale: {box: [5.6, 2.4, 6.8, 3.6]}
spec: "G[0,40] F[0,12] base & F[8,24] G[0,4] scale"
