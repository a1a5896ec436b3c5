# Feasible (witness: charger-team.csv, accepted by `stlctl check`): two TurtleBot-like robots
# must always be within 10 s of a charger (until t = 8) and the two observation spots are
# allocated between them.  Witness: each robot drives from its charger to the spot above it
# (~4 s), waits until 5 s, and is back on its charger by ~9 s.
# Issue 20: reported "infeasible" in 1 s because one strengthening (G ch1 | ch2) walled the
# spots off.
name: trust-charger-team
version: 2
workspace: {box: [0, 0, 8, 4]}
tau: 0.1
robots:
  r1: {start: [1.0, 1.0, 1.5707963267948966], v: [-0.26, 0.5], omega: [-1.5, 1.5], radius: 0.18}
  r2: {start: [7.0, 1.0, 1.5707963267948966], v: [-0.26, 0.5], omega: [-1.5, 1.5], radius: 0.18}
separation: 0.1
regions:
  ch1: {box: [0.5, 0.5, 1.5, 1.5]}
  ch2: {box: [6.5, 0.5, 7.5, 1.5]}
  O1: {box: [1.0, 2.6, 2.0, 3.4]}
  O2: {box: [6.0, 2.6, 7.0, 3.4]}
spec: >-
  G[0,8] (r1.ch1 | r1.ch2 | F[0,10] (r1.ch1 | r1.ch2)) &
  G[0,8] (r2.ch1 | r2.ch2 | F[0,10] (r2.ch1 | r2.ch2)) &
  F[0,8] (r1.O1 | r2.O1) & F[0,8] (r1.O2 | r2.O2)
planner: {time_limit: 3}
