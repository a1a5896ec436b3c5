# Two patrols over one window: for 30 s, pass by the north post at least every 10 s and by
# the south post at least every 10 s.
#   - G[0,30] F[0,10] n & G[0,30] F[0,10] s overlap (Assumption 2 forbids it); the scheduler
#     unrolls each patrol into a chain of visits and interleaves the two chains.
#   - Feasible: the posts are 3 m apart (edge to edge ~1.8 m), ~2 s at the planner's cap of
#     0.6 x 1.5 = 0.9 m/s, so going back and forth gives a visit to each every ~4-5 s.
name: two-patrols
workspace: {box: [0, 0, 8, 8]}
tau: 0.1
robot:
  start: [4.0, 4.0, 1.5707963267948966]
  v: [-1.5, 1.5]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.15
obstacles:
  - {box: [1.0, 3.6, 2.0, 4.4]}
regions:
  n: {box: [3.4, 5.0, 4.6, 6.2]}
  s: {box: [3.4, 1.8, 4.6, 3.0]}
spec: "G[0,30] F[0,10] n & G[0,30] F[0,10] s"
