# INFEASIBLE on purpose: the goal is about 5.4 m away but must be reached within 1 s at
# v_max = 3 m/s.  Small budgets so the planner gives up quickly (status infeasible, exit 1).
name: unreachable
workspace: {box: [0, 0, 6, 4]}
tau: 0.2
robot:
  start: [0.5, 0.5, 0.0]
  v: [-3, 3]
  omega: [-1.0471975511965976, 1.0471975511965976]
regions:
  goal: {box: [5.0, 3.0, 5.8, 3.8]}
spec: "F[0,1] goal"
planner: {attempts: 2, backtracks: 0, tree_budget: 200, time_limit: 5}
