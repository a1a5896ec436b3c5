# Wide random mission seed 48 (tests/randmission.py: random_case(48, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up after 30 attempts.
# A forward-only robot at 0.52 rad/s patrols mill (G[8.05,153.75] F[0,60.1]) and must be at
# cove in three windows.  The tour held the patrol to its last window (so it visited cove's
# later window first and waited there past the patrol's deadline).
# tests/test_random_wide.py and tests/test_planner_missions.py solve it.
name: random-48
workspace:
  polygon:
  - - 8.82
    - 2.23
  - - 8.82
    - 14.25
  - - -1.28
    - 14.25
  - - -1.28
    - 11.08
  - - 6.48
    - 11.08
  - - 6.48
    - 4.89
  - - -1.28
    - 4.89
  - - -1.28
    - 2.23
tau: 0.05
robot:
  model: unicycle
  start:
  - 3.122
  - 4.248
  - 2.272696
  v:
  - 0.0
  - 1.21
  omega:
  - -0.523
  - 0.523
  radius: 0.29
obstacles:
- box:
  - 7.723
  - 2.593
  - 8.091
  - 2.959
- circle:
    center:
    - -0.06
    - 3.868
    radius: 0.267
- box:
  - 8.435
  - 11.819
  - 8.679
  - 12.143
- circle:
    center:
    - 0.024
    - 4.05
    radius: 0.544
- circle:
    center:
    - 7.847
    - 8.926
    radius: 0.325
- polygon:
  - - 0.424
    - 2.577
  - - 0.471
    - 2.765
  - - 0.422
    - 3.048
  - - 0.075
    - 2.967
  - - 0.009
    - 2.786
  - - -0.102
    - 2.442
  - - 0.212
    - 2.39
regions:
  mill:
    polygon:
    - - 3.954
      - 4.194
    - - 3.582
      - 4.437
    - - 3.174
      - 3.87
    - - 3.491
      - 3.395
    - - 4.023
      - 3.392
    - - 4.415
      - 3.853
  cove:
    box:
    - 6.611
    - 6.688
    - 8.118
    - 8.72
  lab:
    polygon:
    - - 7.656
      - 12.126
    - - 8.132
      - 11.985
    - - 8.273
      - 12.677
    - - 8.145
      - 13.211
    - - 7.62
      - 13.315
    - - 7.046
      - 12.982
    - - 7.194
      - 12.442
spec: G[9.7,201.9] !lab & F[19.35,35.45] cove & F[70.65,86.75] cove & F[121.95,138.05]
  cove & G[8.05,153.75] F[0,60.1] mill
