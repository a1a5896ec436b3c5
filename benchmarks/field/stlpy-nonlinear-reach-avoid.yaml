# Source: vincekurtz/stlpy @ 6de37866e47f (2022-05-31), stlpy/benchmarks/nonlinear_reach_avoid.py (NonlinearReachAvoid) with the
# parameters of examples/nonlinear_reach_avoid.py: goal disc (7.5, 8.5) r 0.75, obstacle disc
# (3.5, 5) r 1.5, T = 15 steps of dt = 0.1 s (1.5 s), x0 = (1, 2, 0), v in [0, 10],
# omega in [-5, 5], state bounds |x|, |y| <= 10.
#   spec there: G[0,T] !O & F[0,T] G.
# Changed for our unicycle: nothing in the model (theirs is the same forward-Euler unicycle,
# eq. (23), at the same dt = tau = 0.1 s and the same bounds, forward only); the workspace is
# [0,10]^2 (theirs [-10,10]^2, unused).  Their disc predicates are r^2 - |p - c|^2, ours the
# signed distance (same sign).  G[0,T] !O is the obstacle.  About 8.4 m in 1.5 s: 5.6 m/s
# average of the 10 m/s allowed.
# Feasible: a stop-and-turn witness reaches the goal at 1.3 s (benchmarks/test_bench_field.py).
name: stlpy-nonlinear-reach-avoid
workspace: {box: [0, 0, 10, 10]}
tau: 0.1
robot:
  start: [1.0, 2.0, 0.0]
  v: [0, 10]
  omega: [-5, 5]
  radius: 0.0
obstacles:
  - {circle: {center: [3.5, 5.0], radius: 1.5}}
regions:
  goal: {circle: {center: [7.5, 8.5], radius: 0.75}}
spec: "F[0,1.5] goal"
