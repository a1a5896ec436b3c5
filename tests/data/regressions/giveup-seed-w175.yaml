# Wide random mission seed 175 (tests/randmission.py: random_case(175, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up at the time limit, still in
# its first attempt of local task 2 after 30 s.  Inside its patrol's region, with another
# target's estimated deadline passed, the patrol stayed no step longer, and the tour (equal
# lateness either way, the patrol nearer) chose the patrol again, one step later, 670
# times, each tour a 2-opt over 7 visits.  Now a patrol hit at this step is not the next
# target again; and the tour remembers its distances.  tests/test_random_wide.py counts
# the selections; tests/test_planner_missions.py solves it.
name: random-175
workspace:
  polygon:
  - - 15.69
    - 0.58
  - - 2.7
    - 0.58
  - - 2.7
    - 9.49
  - - 6.6
    - 9.49
  - - 6.6
    - 2.9
  - - 11.97
    - 2.9
  - - 11.97
    - 9.49
  - - 15.69
    - 9.49
tau: 0.08
robot:
  model: unicycle
  start:
  - 6.172
  - 7.567
  - 2.484193
  v:
  - -1.77
  - 1.77
  omega:
  - -0.857
  - 0.857
  radius: 0.0
obstacles:
- box:
  - 3.518
  - 8.151
  - 4.006
  - 8.633
- box:
  - 5.112
  - 8.163
  - 5.406
  - 8.611
- circle:
    center:
    - 3.664
    - 8.062
    radius: 0.157
- circle:
    center:
    - 15.384
    - 1.078
    radius: 0.164
- box:
  - 14.211
  - 5.51
  - 15.129
  - 7.184
- polygon:
  - - 3.934
    - 7.059
  - - 3.713
    - 7.625
  - - 4.358
    - 7.769
  - - 4.508
    - 7.284
- polygon:
  - - 14.426
    - 0.911
  - - 14.673
    - 1.495
  - - 15.314
    - 1.686
  - - 15.201
    - 0.868
- box:
  - 13.923
  - 4.864
  - 14.445
  - 5.406
- box:
  - 7.945
  - 0.724
  - 8.199
  - 0.984
- box:
  - 12.501
  - 5.611
  - 12.799
  - 5.859
- polygon:
  - - 3.588
    - 8.568
  - - 3.68
    - 8.409
  - - 3.613
    - 8.199
  - - 3.386
    - 8.055
  - - 3.222
    - 8.261
  - - 3.306
    - 8.508
- polygon:
  - - 3.813
    - 8.272
  - - 4.414
    - 8.269
  - - 4.857
    - 8.24
  - - 4.587
    - 7.692
  - - 4.232
    - 7.232
  - - 3.841
    - 7.619
- box:
  - 3.578
  - 7.157
  - 5.172
  - 7.895
- polygon:
  - - 4.864
    - 8.618
  - - 5.284
    - 8.12
  - - 5.0
    - 7.537
  - - 4.221
    - 7.548
  - - 3.998
    - 8.025
  - - 3.852
    - 8.502
  - - 4.308
    - 8.86
- polygon:
  - - 12.603
    - 7.171
  - - 12.461
    - 6.869
  - - 12.346
    - 7.324
- polygon:
  - - 5.323
    - 7.977
  - - 5.68
    - 7.357
  - - 5.061
    - 6.974
  - - 4.446
    - 7.181
  - - 4.613
    - 7.927
- box:
  - 2.916
  - 3.914
  - 3.706
  - 4.9
- polygon:
  - - 13.94
    - 7.562
  - - 14.396
    - 7.336
  - - 14.479
    - 6.789
  - - 13.845
    - 7.017
- box:
  - 14.143
  - 8.735
  - 14.375
  - 9.197
- box:
  - 14.346
  - 1.724
  - 14.822
  - 2.268
- box:
  - 3.776
  - 4.467
  - 4.412
  - 5.105
- circle:
    center:
    - 14.858
    - 8.026
    radius: 0.569
- polygon:
  - - 3.905
    - 8.661
  - - 3.602
    - 8.61
  - - 3.539
    - 8.871
  - - 3.513
    - 9.108
  - - 3.764
    - 9.237
  - - 4.014
    - 9.145
  - - 4.061
    - 8.86
- box:
  - 14.562
  - 7.87
  - 14.996
  - 8.286
- circle:
    center:
    - 13.776
    - 1.333
    radius: 0.153
- circle:
    center:
    - 12.405
    - 8.378
    radius: 0.304
- circle:
    center:
    - 3.687
    - 2.165
    radius: 0.549
- box:
  - 2.844
  - 5.193
  - 4.764
  - 6.453
- box:
  - 13.913
  - 7.162
  - 14.957
  - 8.112
- circle:
    center:
    - 13.572
    - 8.405
    radius: 0.294
- polygon:
  - - 14.253
    - 7.964
  - - 15.607
    - 7.562
  - - 14.643
    - 6.45
  - - 13.3
    - 6.684
- box:
  - 13.972
  - 7.209
  - 14.35
  - 7.633
- polygon:
  - - 3.3
    - 6.008
  - - 3.34
    - 5.812
  - - 3.182
    - 5.753
  - - 3.033
    - 5.858
  - - 3.118
    - 6.007
- circle:
    center:
    - 3.74
    - 2.39
    radius: 0.36
- box:
  - 14.168
  - 1.422
  - 14.64
  - 1.902
- circle:
    center:
    - 4.651
    - 7.283
    radius: 0.265
- polygon:
  - - 14.607
    - 7.891
  - - 14.264
    - 8.218
  - - 14.868
    - 8.554
- polygon:
  - - 13.924
    - 8.209
  - - 13.699
    - 8.193
  - - 13.646
    - 8.417
  - - 13.704
    - 8.564
  - - 13.857
    - 8.655
  - - 14.044
    - 8.581
  - - 14.075
    - 8.386
- box:
  - 14.321
  - 7.712
  - 14.737
  - 8.034
- polygon:
  - - 13.41
    - 5.329
  - - 13.428
    - 5.189
  - - 15.66
    - 5.482
  - - 15.66
    - 5.624
- polygon:
  - - 13.311
    - 5.316
  - - 12.0
    - 5.144
  - - 12.0
    - 5.002
  - - 13.329
    - 5.176
regions:
  reef:
    box:
    - 12.82
    - 5.612
    - 14.411
    - 7.527
  pond:
    circle:
      center:
      - 13.021
      - 6.48
      radius: 0.819
  pad:
    box:
    - 3.509
    - 0.959
    - 4.38
    - 1.709
  loft:
    polygon:
    - - 4.09
      - 0.959
    - - 3.6
      - 0.993
    - - 3.583
      - 1.573
    - - 4.131
      - 1.781
    - - 4.384
      - 1.323
  pit:
    circle:
      center:
      - 14.612
      - 4.769
      radius: 1.05
  lab:
    polygon:
    - - 14.954
      - 4.314
    - - 14.338
      - 3.324
    - - 13.934
      - 4.754
  pier:
    circle:
      center:
      - 5.892
      - 1.355
      radius: 0.386
  shed:
    box:
    - 5.673
    - 0.736
    - 6.308
    - 1.86
  pit2:
    circle:
      center:
      - 15.063
      - 7.762
      radius: 0.507
  hall:
    circle:
      center:
      - 5.786
      - 8.486
      radius: 0.38
spec: F[89.84,103.92] (pier & shed) & F[0,98.96] (pad & loft) & G[77.36,224.32] F[0,42.8]
  (pit & !lab) & F[167.92,182] (pier & shed) & F[128.88,142.96] (pier & shed) & G[119.6,267.12]
  !(pit2 | hall) & G[30.56,32.16] (reef & pond) & G[3.44,267.12] (!hall & !pit2) &
  F[206.96,221.04] (pier & shed)
