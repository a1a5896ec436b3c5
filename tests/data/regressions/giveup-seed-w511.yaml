# Wide random mission seed 511 (tests/randmission.py: random_case(511, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up at b06dec3 (IPOPT infeasible
# on 3 plans, then the time limit while planning; 14-16 s CPU): a forward-only robot at
# 0.547 rad/s stayed at the patrol's ramp (G[99,143.55] F[0,32.7] ramp) until the way to
# pier & loft (F[0,140.55]) still fitted, reached it at 139.95 s, and the pit's window
# (F[138.6,145.8]) then left no time for the 175-degree turn there: the tree's path that
# dropped the turn was a plan IPOPT could not follow.  Now a robot that turns in place
# before its edges leaves a patrol when the tour of the other pending targets, each way
# driven after its turn, is still on time (Attempt.leave_in_time).
name: random-511
workspace:
  box: [1.46, -0.97, 5.46, 7.69]
tau: 0.15
robot:
  model: unicycle
  start: [4.215, 4.592, -2.062189]
  v: [0.0, 1.03]
  omega: [-0.547, 0.547]
  radius: 0.0
obstacles:
- polygon:
  - [1.95, 0.233]
  - [1.817, -0.1]
  - [1.891, -0.481]
  - [2.269, -0.283]
  - [2.352, -0.036]
  - [2.294, 0.22]
- circle:
    center: [3.502, 1.37]
    radius: 0.184
- box: [2.824, 0.653, 3.274, 0.995]
- polygon:
  - [3.578, 1.988]
  - [3.224, 2.044]
  - [2.972, 1.829]
  - [3.112, 1.347]
  - [3.419, 1.152]
  - [3.846, 1.328]
  - [3.813, 1.674]
- circle:
    center: [4.374, -0.132]
    radius: 0.576
- box: [2.843, 1.527, 3.153, 1.895]
- box: [4.268, 0.093, 4.652, 0.497]
- circle:
    center: [2.581, 4.945]
    radius: 0.305
- polygon:
  - [2.394, 3.699]
  - [2.488, 4.13]
  - [2.135, 4.059]
  - [2.155, 3.693]
- circle:
    center: [4.071, 0.119]
    radius: 0.886
- polygon:
  - [3.567, 5.904]
  - [3.461, 5.638]
  - [3.729, 5.548]
  - [3.765, 5.844]
- circle:
    center: [1.898, 4.718]
    radius: 0.187
- polygon:
  - [2.174, 4.881]
  - [1.809, 4.737]
  - [1.68, 4.238]
  - [2.029, 4.075]
  - [2.362, 3.725]
  - [2.565, 4.204]
  - [2.657, 4.652]
- circle:
    center: [2.703, 4.721]
    radius: 0.296
- polygon:
  - [4.552, -0.231]
  - [4.588, -0.101]
  - [4.57, 0.066]
  - [4.39, 0.113]
  - [4.363, -0.022]
  - [4.414, -0.15]
- circle:
    center: [2.101, 1.774]
    radius: 0.3
- box: [4.532, 3.982, 5.092, 4.594]
- polygon:
  - [2.657, 2.705]
  - [2.862, 2.365]
  - [3.117, 2.527]
  - [3.301, 2.818]
  - [2.917, 3.101]
- circle:
    center: [2.993, -0.297]
    radius: 0.292
- polygon:
  - [2.828, 2.318]
  - [2.949, 2.439]
  - [2.84, 2.567]
  - [2.711, 2.485]
  - [2.596, 2.452]
  - [2.645, 2.328]
  - [2.735, 2.256]
- polygon:
  - [3.337, 0.6]
  - [2.747, 1.468]
  - [2.295, 0.797]
- box: [2.581, 0.484, 2.889, 0.936]
- circle:
    center: [3.375, 0.05]
    radius: 0.425
- box: [1.721, 0.793, 2.571, 1.709]
regions:
  crag:
    polygon:
    - [4.092, 3.014]
    - [3.335, 2.795]
    - [3.107, 2.343]
    - [3.505, 1.655]
    - [4.368, 1.9]
  well:
    polygon:
    - [4.18, 1.79]
    - [3.893, 1.504]
    - [4.2, 1.373]
    - [4.421, 1.163]
    - [4.744, 1.332]
    - [4.722, 1.725]
    - [4.473, 1.959]
  pier:
    box: [4.043, 6.76, 4.801, 7.455]
  loft:
    box: [3.692, 6.742, 4.767, 7.36]
  ramp:
    circle:
      center: [3.243, 5.526]
      radius: 0.808
  pit:
    box: [4.595, 1.071, 5.343, 2.454]
  dock:
    circle:
      center: [2.611, 1.252]
      radius: 0.974
spec: G[4.8,74.55] F[0,21.15] crag & F[0,140.55] (pier & loft) & F[46.2,51.6] well
  & F[7.2,12.6] well & F[26.7,32.1] well & F[65.7,71.1] well & G[99,143.55] F[0,32.7]
  ramp & F[138.6,145.8] pit & G[0,176.25] !dock & F[107.1,114.3] pit
