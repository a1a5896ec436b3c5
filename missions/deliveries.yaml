# Deliveries with a TurtleBot-like robot (issue 22): four drops with deadlines, then a dock
# on a charger for 8 s, within 150 s, in a 14 x 8 m room with a table in the middle.
#   - Robot: radius 0.18 m, v in [-0.26, 0.5] m/s, omega in [-1.5, 1.5] rad/s; the planner's
#     cap is the default 0.6 x 0.5 = 0.3 m/s.
#   - The drops and the dock are ~30 m of travel around the table (~100 s at the cap).  With
#     the default objective (smooth) the visits spread over the windows; with
#     `optimizer.objective: time` every drop is made as early as the robot can
#     (tests/test_objective.py: >= 30 % earlier), and with `robust` and
#     `optimizer.robustness: 0.2` the robot docks >= 0.2 m inside the charger.
name: deliveries
workspace: {box: [0, 0, 14, 8]}
tau: 0.2
robot:
  start: [1.0, 1.0, 0.0]
  v: [-0.26, 0.5]
  omega: [-1.5, 1.5]
  radius: 0.18
obstacles:
  - {box: [4.0, 2.8, 10.0, 5.2]}
regions:
  a: {box: [12.0, 0.8, 13.0, 1.8]}
  b: {box: [12.0, 6.2, 13.0, 7.2]}
  c: {box: [6.5, 6.3, 7.5, 7.3]}
  d: {box: [1.0, 6.2, 2.0, 7.2]}
  charger: {box: [0.6, 3.6, 1.6, 4.4]}
spec: "F[0,60] a & F[0,100] b & F[0,140] c & F[0,140] d & F[0,150] G[0,8] charger"
