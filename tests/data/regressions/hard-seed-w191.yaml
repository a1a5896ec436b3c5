# Wide random mission seed 191 (tests/randmission.py: random_case(191, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up after 30 attempts.
# A forward-only robot at 0.34 m/s and 0.475 rad/s starts 1 cm closer to a door's wall than
# the planner's free space allows (radius + margin + 2 cm), though `check` accepts it: no RRT
# edge could leave it.  The planner now gives such a start a way out
# (stlctl.planner.space.start_exit).  K = 4376: the whole solve then rests on IPOPT at long
# K, so the file is not a giveup-seed-* one (test_planner_missions.py would ask it to solve
# within the default time limit); tests/test_random_wide.py plans it, and
# tests/test_random_missions.py judges it whenever it solves.
name: random-191
workspace:
  polygon:
  - - -1.09
    - 1.19
  - - -1.09
    - 10.92
  - - 6.38
    - 10.92
  - - 6.38
    - 7.73
  - - 1.02
    - 7.73
  - - 1.02
    - 4.38
  - - 6.38
    - 4.38
  - - 6.38
    - 1.19
tau: 0.1
robot:
  model: unicycle
  start:
  - 0.199
  - 5.892
  - 3.064496
  v:
  - 0.0
  - 0.34
  omega:
  - -0.475
  - 0.475
  radius: 0.2
obstacles:
- box:
  - 4.797
  - 1.779
  - 6.073
  - 2.901
- box:
  - 3.606
  - 7.768
  - 4.558
  - 9.676
- polygon:
  - - 0.903
    - 9.557
  - - 0.916
    - 8.972
  - - 0.366
    - 8.942
- circle:
    center:
    - 0.345
    - 8.218
    radius: 0.303
- polygon:
  - - 1.996
    - 9.723
  - - 1.777
    - 9.607
  - - 1.514
    - 9.61
  - - 1.223
    - 9.761
  - - 1.395
    - 10.095
  - - 1.596
    - 10.116
  - - 2.034
    - 10.114
- polygon:
  - - 0.473
    - 8.549
  - - 1.144
    - 9.012
  - - 1.084
    - 8.129
- polygon:
  - - 4.837
    - 2.066
  - - 5.267
    - 1.599
  - - 4.485
    - 1.269
- circle:
    center:
    - 2.617
    - 3.825
    radius: 0.511
- circle:
    center:
    - 0.669
    - 2.616
    radius: 0.525
- box:
  - 0.834
  - 2.556
  - 1.954
  - 4.19
- box:
  - 1.59
  - 9.201
  - 2.768
  - 10.269
- polygon:
  - - 0.324
    - 6.316
  - - 0.309
    - 6.128
  - - 0.99
    - 6.074
  - - 0.99
    - 6.264
- polygon:
  - - -0.174
    - 6.355
  - - -1.06
    - 6.425
  - - -1.06
    - 6.236
  - - -0.189
    - 6.167
- polygon:
  - - 0.342
    - 6.541
  - - 0.32
    - 6.267
  - - 0.99
    - 6.214
  - - 0.99
    - 6.49
- polygon:
  - - -0.157
    - 6.58
  - - -1.06
    - 6.651
  - - -1.06
    - 6.375
  - - -0.178
    - 6.306
regions:
  dock:
    polygon:
    - - -0.38
      - 5.531
    - - 0.135
      - 5.568
    - - 0.374
      - 4.948
    - - 0.144
      - 4.443
    - - -0.436
      - 4.465
    - - -0.784
      - 4.999
  cliff:
    polygon:
    - - -0.411
      - 6.626
    - - -0.327
      - 7.113
    - - -0.011
      - 7.318
    - - 0.401
      - 7.295
    - - 0.638
      - 6.879
    - - 0.396
      - 6.635
    - - 0.08
      - 6.429
spec: F[0,16.4] dock & F[417.6,437.6] cliff
