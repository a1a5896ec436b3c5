# Key and door: "keep out of the door until you hold the key" (true until, §2.1), and reach
# the goal behind the door, both within 25 s.
#   - A wall at x = 7 splits the room; its only gap (y in [5, 6.4]) is closed by the door:
#     a 0.2 m robot clears the wall's ends only with its centre in y in [5.2, 6.2], which the
#     door covers up to a 0.02 m sliver that the optimiser's margin (0.05 m) excludes.
#   - The key is on the start's side, so the robot fetches it first (about 6.5 m); from then on
#     !door is no longer required and it crosses the door to the goal (about 9.5 m more).
#   - Feasible: 16 m at the planner's cap of 0.6 x 2 = 1.2 m/s is about 13 s of 25 s.  Planned
#     as G[0,25] !door & F[0,25] key (the paper's reading of until) it would be infeasible:
#     the door would be a wall for good, and the goal is only reachable through it.
name: key-and-door
workspace: {box: [0, 0, 12, 8]}
tau: 0.1
robot:
  start: [1.0, 1.0, 0.0]
  v: [-2, 2]
  omega: [-1.0471975511965976, 1.0471975511965976]
  radius: 0.2
obstacles:
  - {box: [6.8, 0.0, 7.4, 5.0]}
  - {box: [6.8, 6.4, 7.4, 8.0]}
regions:
  door: {box: [6.8, 5.22, 7.4, 6.18]}
  key: {box: [2.5, 6.2, 3.7, 7.4]}
  goal: {box: [9.8, 1.0, 11.0, 2.2]}
spec: "!door U[0,25] key & F[0,25] goal"
