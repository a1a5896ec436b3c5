# A tight window: reach the goal within 10 s along a 3 m-wide corridor.
#   - The goal (margin included) is about 8.95 m from the start: 0.9 v_max for the whole 10 s.
#   - The planner's default cap (planner.speed_margin 0.6 x v_max = 0.6 m/s) cannot get there;
#     the planner raises the cap on its own (up to v_max) and plans again.
#   - Feasible: the start heading points at the goal, so the unicycle drives straight at
#     0.9 m/s <= v_max = 1 m/s.
name: tight-window
workspace: {box: [0, 0, 12, 3]}
tau: 0.1
robot:
  start: [1.0, 1.5, 0.0]
  v: [-1, 1]
  omega: [-1.0, 1.0]
obstacles: []
regions:
  goal: {box: [9.9, 0.9, 11.1, 2.1]}
spec: "F[0,10] goal"
