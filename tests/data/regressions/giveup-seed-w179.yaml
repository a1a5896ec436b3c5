# Wide random mission seed 179 (tests/randmission.py: random_case(179, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up at the time limit.  A
# forward-only robot at 0.58 rad/s: three of its four local tasks end with a best-effort
# lookahead tree towards the next target, whose paths, re-timed with a turn before every
# edge, ran past the local task's end; the fallback kept them unturned (corners of 32-173
# degrees with no hold) and IPOPT found two plans infeasible.  Now such a path is cut after
# the last vertex it reaches in time.  tests/test_random_wide.py tests the cut;
# tests/test_planner_missions.py solves it.
name: random-179
workspace:
  polygon:
  - - -0.02
    - 8.24
  - - -0.02
    - -0.17
  - - 7.92
    - -0.17
  - - 7.92
    - 2.31
  - - 2.23
    - 2.31
  - - 2.23
    - 5.83
  - - 7.92
    - 5.83
  - - 7.92
    - 8.24
tau: 0.08
robot:
  model: unicycle
  start:
  - 1.781
  - 6.266
  - -0.643496
  v:
  - 0.0
  - 2.43
  omega:
  - -0.578
  - 0.578
  radius: 0.0
obstacles:
- box:
  - 0.624
  - 1.74
  - 1.402
  - 2.666
- box:
  - 0.322
  - 0.398
  - 0.922
  - 0.754
- polygon:
  - - 5.374
    - 0.369
  - - 5.481
    - 0.587
  - - 5.238
    - 0.535
- circle:
    center:
    - 0.466
    - 7.144
    radius: 0.273
- box:
  - 1.811
  - 0.618
  - 2.333
  - 1.4
- box:
  - 0.243
  - 5.941
  - 0.583
  - 6.655
- box:
  - 1.317
  - 1.096
  - 1.847
  - 1.462
- polygon:
  - - 0.666
    - 1.457
  - - 0.902
    - 1.489
  - - 0.762
    - 1.704
- circle:
    center:
    - 2.871
    - 6.202
    radius: 0.204
- circle:
    center:
    - 5.275
    - 0.879
    radius: 0.677
- box:
  - 6.803
  - -0.124
  - 7.213
  - 0.206
- polygon:
  - - 2.397
    - 0.114
  - - 2.171
    - 0.853
  - - 1.528
    - 0.925
  - - 1.013
    - 0.421
  - - 1.791
    - -0.102
- circle:
    center:
    - 0.756
    - 0.928
    radius: 0.524
- circle:
    center:
    - 0.524
    - 2.657
    radius: 0.477
- polygon:
  - - 0.634
    - 1.746
  - - 1.072
    - 1.684
  - - 1.264
    - 2.007
  - - 0.707
    - 2.289
- polygon:
  - - 0.807
    - 1.761
  - - 0.838
    - 1.612
  - - 0.984
    - 1.552
  - - 1.034
    - 1.719
  - - 1.032
    - 1.839
  - - 0.839
    - 1.91
- polygon:
  - - 0.648
    - 7.874
  - - 0.221
    - 7.67
  - - 0.193
    - 7.275
  - - 0.294
    - 6.975
  - - 0.727
    - 6.843
  - - 0.854
    - 7.225
  - - 0.904
    - 7.557
- circle:
    center:
    - 3.3
    - 6.198
    radius: 0.268
- circle:
    center:
    - 6.994
    - 2.122
    radius: 0.168
- circle:
    center:
    - 5.358
    - 6.827
    radius: 0.238
- circle:
    center:
    - 2.389
    - 1.113
    radius: 0.577
- polygon:
  - - 1.804
    - 7.602
  - - 1.981
    - 7.798
  - - 1.882
    - 7.989
  - - 1.716
    - 8.027
  - - 1.473
    - 8.01
  - - 1.525
    - 7.684
- polygon:
  - - 6.706
    - 0.555
  - - 6.131
    - 0.366
  - - 6.53
    - 0.046
regions:
  dock:
    polygon:
    - - 0.511
      - 4.796
    - - 0.7
      - 4.224
    - - 1.242
      - 4.616
    - - 1.213
      - 5.029
    - - 0.594
      - 5.454
  gate:
    box:
    - 6.071
    - 6.991
    - 6.917
    - 8.161
  shed:
    box:
    - 1.192
    - 0.458
    - 2.182
    - 1.29
  cliff:
    box:
    - 1.404
    - 5.079
    - 2.177
    - 5.672
  nest:
    circle:
      center:
      - 1.775
      - 5.426
      radius: 0.402
  cliff2:
    box:
    - 3.59
    - 6.447
    - 5.661
    - 8.182
spec: F[3.84,6.4] dock & F[253.92,253.92] G[0,3.36] cliff2 & G[38.64,44.08] F[0,2.72]
  (cliff & nest) & F[0,24.48] (gate | shed)
