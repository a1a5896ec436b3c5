# INFEASIBLE on purpose (for tests), and not seen before planning: a and b lie 5 m either side
# of the start and both must be reached within 3 s.  Each alone is within v_max x 3 s = 12 m,
# so no single target is out of reach, but both need at least 5 + 11 = 16 m: the planner keeps
# trying orders and trees until its budgets or the time limit end.
name: infeasible-two-ways
workspace: {box: [0, 0, 20, 4]}
tau: 0.1
robot:
  start: [10.0, 2.0, 0.0]
  v: [-4, 4]
  omega: [-1.0471975511965976, 1.0471975511965976]
regions:
  a: {box: [4.0, 1.5, 5.0, 2.5]}
  b: {box: [15.0, 1.5, 16.0, 2.5]}
spec: "F[0,3] a & F[0,3] b"
planner: {time_limit: 10}
