# Wide random mission seed 100 (tests/randmission.py: random_case(100, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up after 30 attempts.
# The start is 2 mm closer to an obstacle than the planner's free space allows (radius +
# margin + 2 cm), though `check` accepts it: no RRT edge could leave it.  The planner now
# gives such a start a way out (stlctl.planner.space.start_exit).
# tests/test_random_wide.py and tests/test_planner_missions.py solve it.
name: random-100
workspace:
  polygon:
  - - 8.93
    - 2.66
  - - 0.29
    - 2.66
  - - 0.29
    - 7.69
  - - 5.91
    - 7.69
  - - 5.91
    - 13.18
  - - 8.93
    - 13.18
tau: 0.2
robot:
  model: unicycle
  start:
  - 5.231
  - 5.488
  - 2.497993
  v:
  - -0.24
  - 0.24
  omega:
  - -1.343
  - 1.343
  radius: 0.27
obstacles:
- box:
  - 0.569
  - 2.737
  - 1.127
  - 3.165
- polygon:
  - - 8.198
    - 10.142
  - - 7.585
    - 10.185
  - - 6.969
    - 10.579
  - - 7.077
    - 11.442
  - - 7.776
    - 11.326
  - - 8.088
    - 10.932
- polygon:
  - - 5.902
    - 7.136
  - - 6.584
    - 6.213
  - - 5.637
    - 6.443
- circle:
    center:
    - 8.351
    - 6.502
    radius: 0.413
- circle:
    center:
    - 7.632
    - 5.815
    radius: 0.703
- polygon:
  - - 7.727
    - 4.673
  - - 7.226
    - 4.609
  - - 6.867
    - 4.767
  - - 7.11
    - 5.339
  - - 7.668
    - 5.365
- polygon:
  - - 5.627
    - 2.921
  - - 5.412
    - 3.388
  - - 5.835
    - 3.562
- circle:
    center:
    - 6.764
    - 5.531
    radius: 0.521
- box:
  - 8.303
  - 3.67
  - 8.591
  - 3.89
- circle:
    center:
    - 6.1
    - 4.578
    radius: 0.445
- polygon:
  - - 6.548
    - 5.045
  - - 6.356
    - 4.829
  - - 6.066
    - 4.964
  - - 6.232
    - 5.137
- circle:
    center:
    - 7.466
    - 6.931
    radius: 0.573
- box:
  - 6.411
  - 8.673
  - 6.835
  - 9.651
- circle:
    center:
    - 1.999
    - 4.449
    radius: 0.414
- polygon:
  - - 2.236
    - 3.396
  - - 2.263
    - 3.724
  - - 2.627
    - 4.133
  - - 2.94
    - 3.75
  - - 3.004
    - 3.426
  - - 2.557
    - 3.173
- polygon:
  - - 4.218
    - 5.034
  - - 4.362
    - 4.932
  - - 8.9
    - 11.295
  - - 8.9
    - 11.599
- polygon:
  - - 3.847
    - 4.513
  - - 2.546
    - 2.69
  - - 2.763
    - 2.69
  - - 3.991
    - 4.411
- polygon:
  - - 4.162
    - 5.074
  - - 4.4
    - 4.905
  - - 8.9
    - 11.216
  - - 8.9
    - 11.718
- polygon:
  - - 3.791
    - 4.553
  - - 2.462
    - 2.69
  - - 2.82
    - 2.69
  - - 4.028
    - 4.384
regions:
  den:
    polygon:
    - - 4.726
      - 4.705
    - - 5.333
      - 4.636
    - - 5.612
      - 4.073
    - - 5.376
      - 3.349
    - - 4.849
      - 3.351
    - - 4.447
      - 3.718
    - - 4.126
      - 4.152
  mill:
    box:
    - 4.704
    - 4.845
    - 5.431
    - 5.673
  nest:
    box:
    - 3.066
    - 4.612
    - 4.148
    - 5.274
  shed:
    polygon:
    - - 2.677
      - 5.377
    - - 2.13
      - 6.282
    - - 3.155
      - 7.035
    - - 4.207
      - 6.228
    - - 3.567
      - 5.504
spec: G[15.6,17.2] (den & !mill) & G[46.2,50.6] F[0,2.6] shed & F[0,38.2] G[0,4.8]
  nest
