# Feasible (witness: charger-one.csv, accepted by `stlctl check`): always within 10 s of the
# charger until t = 8, and the observation spot by t = 8.  The strengthening G[0,8] ch (stay
# on the charger) walls the spot off; the spec itself does not.  Witness: to the spot (~4 s),
# wait until 5 s, back on the charger by ~9 s.
name: trust-charger-one
workspace: {box: [0, 0, 6, 4]}
tau: 0.1
robot:
  start: [1.0, 1.0, 1.5707963267948966]
  v: [-0.26, 0.5]
  omega: [-1.5, 1.5]
  radius: 0.18
regions:
  ch: {box: [0.5, 0.5, 1.5, 1.5]}
  obs: {box: [1.0, 2.6, 2.0, 3.4]}
spec: "G[0,8] (ch | F[0,10] ch) & F[0,8] obs"
planner: {time_limit: 3}
