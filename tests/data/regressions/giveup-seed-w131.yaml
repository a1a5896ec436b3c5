# Wide random mission seed 131 (tests/randmission.py: random_case(131, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up: IPOPT found all 4 plans
# infeasible near step 14.  A forward-only robot at 1.26 rad/s faces north and its first
# target is south-east; plans left the start at once, with no hold to turn from the start
# heading (only later corners had one).  Now an edge from the start holds for that turn.
# tests/test_random_wide.py plans it; tests/test_planner_missions.py solves it.
name: random-131
workspace:
  polygon:
  - - 9.37
    - -0.84
  - - -1.55
    - -0.84
  - - -1.55
    - 2.96
  - - 5.86
    - 2.96
  - - 5.86
    - 7.72
  - - 9.37
    - 7.72
tau: 0.1
robot:
  model: unicycle
  start:
  - 4.605
  - 2.099
  - 1.651093
  v:
  - 0.0
  - 2.06
  omega:
  - -1.259
  - 1.259
  radius: 0.15
obstacles:
- box:
  - 7.188
  - 5.265
  - 7.832
  - 6.153
- box:
  - 1.888
  - 0.85
  - 3.484
  - 1.752
- circle:
    center:
    - -0.746
    - 1.765
    radius: 0.59
- circle:
    center:
    - 7.454
    - 4.37
    radius: 0.523
- box:
  - 0.513
  - 1.972
  - 1.039
  - 2.406
- polygon:
  - - 7.321
    - 0.535
  - - 7.128
    - 0.365
  - - 8.163
    - -0.81
  - - 8.506
    - -0.81
- polygon:
  - - 7.057
    - 0.835
  - - 5.211
    - 2.93
  - - 4.868
    - 2.93
  - - 6.864
    - 0.665
regions:
  crag:
    box:
    - 6.282
    - -0.092
    - 7.381
    - 0.85
  crag2:
    box:
    - 5.585
    - -0.465
    - 6.644
    - 0.199
  marsh:
    circle:
      center:
      - 6.815
      - 0.455
      radius: 0.766
  pad:
    polygon:
    - - 7.867
      - 3.16
    - - 6.794
      - 2.115
    - - 6.614
      - 3.117
  dune:
    box:
    - 6.927
    - 0.166
    - 8.081
    - 1.231
  ramp:
    box:
    - 7.763
    - 1.614
    - 8.853
    - 3.42
  pier:
    box:
    - 6.011
    - 4.359
    - 6.741
    - 5.305
spec: F[228.2,228.2] G[0,3.8] (ramp | dune) & G[112.5,206] !pier & G[5.3,10.4] F[0,3.3]
  crag & F[0,20.6] (crag2 | marsh) & F[14.9,33.8] pad
