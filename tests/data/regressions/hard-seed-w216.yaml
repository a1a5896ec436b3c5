# Wide random mission seed 216 (tests/randmission.py: random_case(216, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gives up: IPOPT finds all 4 plans
# infeasible (Infeasible_Problem_Detected).  A forward-only robot that turns fast (1.99
# rad/s): its plans follow corners while driving, U-turns of 178-180 degrees included, with
# no hold (the tree's times leave none), in a room with a door.  Turning in place at the
# corners a robot cannot drive round at the cap (cut by more than 0.1 m on an arc of radius
# v_cap / omega_max) solved it and seed 223 in 1.5 s CPU, but made IPOPT 2-7x slower on
# wide seeds 300, 331, 404 and 423: not adopted.  Not a giveup-seed-* file:
# tests/test_random_missions.py judges it whenever it solves and checks its witness.
name: random-216
workspace:
  polygon:
  - - 12.48
    - 9.15
  - - -0.5
    - 9.15
  - - -0.5
    - 1.63
  - - 2.84
    - 1.63
  - - 2.84
    - 5.9
  - - 8.18
    - 5.9
  - - 8.18
    - 1.63
  - - 12.48
    - 1.63
tau: 0.08
robot:
  model: unicycle
  start:
  - 9.239
  - 7.352
  - -1.879793
  v:
  - 0.0
  - 0.87
  omega:
  - -1.99
  - 1.99
  radius: 0.08
obstacles:
- polygon:
  - - 1.753
    - 6.889
  - - 1.91
    - 6.671
  - - 2.039
    - 6.899
  - - 2.081
    - 7.078
  - - 1.89
    - 7.192
  - - 1.665
    - 7.141
- circle:
    center:
    - 1.898
    - 6.613
    radius: 0.329
- polygon:
  - - 3.956
    - 7.471
  - - 3.946
    - 7.222
  - - 4.145
    - 7.054
  - - 4.354
    - 7.2
  - - 4.48
    - 7.401
  - - 4.332
    - 7.664
  - - 4.069
    - 7.674
- box:
  - 0.773
  - 7.424
  - 1.173
  - 7.914
- box:
  - 8.875
  - 7.793
  - 10.677
  - 8.881
- box:
  - 4.146
  - 7.016
  - 4.424
  - 7.468
- polygon:
  - - 1.957
    - 7.262
  - - 1.438
    - 7.805
  - - 1.055
    - 7.157
- box:
  - 10.7
  - 2.892
  - 11.092
  - 3.24
- box:
  - 8.372
  - 7.859
  - 9.038
  - 8.411
- circle:
    center:
    - 11.964
    - 3.57
    radius: 0.488
- polygon:
  - - 2.451
    - 7.803
  - - 1.903
    - 7.87
  - - 1.312
    - 7.207
  - - 1.941
    - 6.858
  - - 2.38
    - 7.208
- box:
  - 8.797
  - 3.27
  - 9.409
  - 3.65
- box:
  - 4.002
  - 7.036
  - 4.234
  - 7.484
- box:
  - 11.638
  - 6.111
  - 12.312
  - 6.615
- box:
  - 0.489
  - 4.518
  - 2.227
  - 5.646
- polygon:
  - - 2.053
    - 7.106
  - - 3.39
    - 7.21
  - - 3.235
    - 8.182
  - - 2.363
    - 8.047
- circle:
    center:
    - 0.315
    - 6.245
    radius: 0.762
- circle:
    center:
    - 1.285
    - 8.217
    radius: 0.666
- polygon:
  - - 9.652
    - 3.064
  - - 9.506
    - 2.485
  - - 10.137
    - 2.436
  - - 10.502
    - 3.043
- polygon:
  - - 11.056
    - 3.944
  - - 11.419
    - 4.346
  - - 11.103
    - 4.465
- box:
  - 8.912
  - 2.213
  - 9.558
  - 3.005
- polygon:
  - - 6.879
    - 6.449
  - - 7.052
    - 6.472
  - - 7.125
    - 5.93
  - - 6.949
    - 5.93
- polygon:
  - - 6.844
    - 6.707
  - - 6.518
    - 9.12
  - - 6.694
    - 9.12
  - - 7.017
    - 6.73
- polygon:
  - - 7.476
    - 6.529
  - - 7.723
    - 6.563
  - - 7.809
    - 5.93
  - - 7.557
    - 5.93
- polygon:
  - - 7.441
    - 6.787
  - - 7.126
    - 9.12
  - - 7.378
    - 9.12
  - - 7.689
    - 6.821
regions:
  loft:
    box:
    - 9.53
    - 6.664
    - 10.895
    - 7.485
  ridge:
    circle:
      center:
      - 6.506
      - 6.622
      radius: 0.655
  well:
    polygon:
    - - 7.707
      - 6.869
    - - 7.041
      - 7.448
    - - 6.681
      - 6.633
  dock:
    box:
    - 10.818
    - 6.558
    - 11.783
    - 7.625
spec: G[3.44,66.8] F[0,25.12] loft & F[10.4,17.6] (ridge & !well) & F[53.6,60.8] (ridge
  & !well) & F[0,100.72] dock & F[32,39.2] (ridge & !well)
