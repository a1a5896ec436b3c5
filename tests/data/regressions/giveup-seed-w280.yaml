# Wide random mission seed 280 (tests/randmission.py: random_case(280, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up at the 60 s wall-clock limit
# (load ~10): a forward-only robot (v in [0, 0.4]) turning at 1.44 rad/s, facing east, whose
# first way leads west inside an until's !hall; K = 3239.  Its edges did not steer turns
# (only robots slower than 1 rad/s), so the plan's U-turn (2.9 rad) after a one-step edge
# was driven at the cap, and IPOPT called the first plan infeasible (coarse 120 + fine 63
# iterations, 5.6 s CPU) before a slower second plan solved (10.3 s CPU in all).  Since tree
# paths of such robots hold before corners sharper than SHARP_CORNER (2 rad), the first plan
# solves (3.0 s CPU).
name: random-280
workspace:
  box: [-0.84, -0.05, 9.05, 8.12]
tau: 0.1
robot:
  model: unicycle
  start: [3.189, 5.163, 0.004496]
  v: [0.0, 0.4]
  omega: [-1.435, 1.435]
  radius: 0.17
obstacles:
- box: [3.737, 5.101, 4.723, 6.185]
- polygon:
  - [7.708, 5.293]
  - [6.994, 5.645]
  - [7.535, 6.634]
  - [8.383, 6.156]
- polygon:
  - [2.627, 5.501]
  - [2.851, 5.456]
  - [3.385, 8.09]
  - [3.152, 8.09]
- polygon:
  - [2.54, 5.07]
  - [1.508, -0.02]
  - [1.741, -0.02]
  - [2.764, 5.025]
- polygon:
  - [2.662, 5.494]
  - [2.823, 5.462]
  - [3.356, 8.09]
  - [3.188, 8.09]
- polygon:
  - [2.574, 5.063]
  - [1.544, -0.02]
  - [1.712, -0.02]
  - [2.736, 5.03]
regions:
  well:
    box: [1.548, 4.755, 2.486, 5.891]
  lab:
    box: [1.803, 6.0, 3.152, 6.829]
  vault:
    circle:
      center: [2.736, 6.849]
      radius: 0.732
  hall:
    circle:
      center: [4.054, 3.96]
      radius: 0.664
spec: F[319.5,319.5] G[0,4.4] vault & (!hall U[11.3,14.2] (well & !lab))
