# INFEASIBLE on purpose (for tests): the goal is 9.6 m from the start (to its nearest
# corner), but must be reached within 2 s; at v_max = 4 m/s the robot covers at most 8 m.
# The mission is valid input (exit 0 from `stlctl validate`); `stlctl solve` must end with
# status `infeasible` (exit 1).
name: infeasible-out-of-reach
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [0.5, 0.5, 0.0]
  v: [-4, 4]
  omega: [-1.0471975511965976, 1.0471975511965976]
regions:
  goal: {box: [9.0, 5.0, 9.8, 5.8]}
spec: "F[0,2] goal"
planner: {time_limit: 10}
