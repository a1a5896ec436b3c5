# Feasible (witness: response-doorway.csv, accepted by `stlctl check`): a TurtleBot-like
# robot in two rooms joined by a 1 m doorway.  Whenever it is in the doorway before t = 60 it
# must reach the desk within 10 s; the printer in [20, 50]; home in [62, 90].
# The witness goes through the door at ~10 s, to the desk (~17 s), the printer (~25 s), waits
# there until 58 s and goes home through the door after t = 60.
# Issue 20: this kind of mission was reported "infeasible" after every strengthening failed.
name: trust-response-doorway
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [1.0, 1.0, 0.0]
  v: [-0.26, 0.5]
  omega: [-1.5, 1.5]
  radius: 0.18
obstacles:
  - {box: [4.9, 0.0, 5.1, 2.5]}
  - {box: [4.9, 3.5, 5.1, 6.0]}
regions:
  door: {box: [4.7, 2.5, 5.3, 3.5]}
  desk: {box: [6.5, 0.8, 7.5, 1.8]}
  printer: {box: [8.2, 4.0, 9.2, 5.0]}
  home: {box: [0.8, 4.0, 1.8, 5.0]}
spec: "G[0,60] (door -> F[0,10] desk) & F[20,50] printer & F[62,90] home"
planner: {time_limit: 3}
