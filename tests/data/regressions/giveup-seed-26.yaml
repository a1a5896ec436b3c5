# Random mission seed 26 (tests/randmission.py: random_mission(26)), kept from
# benchmarks/bench_random.py (seeds 0..999, 10 s limit) for examination: feasible (the
# generator's stop-and-turn witness at 0.5 v_max is accepted by `stlctl check`), but
# `solve` says infeasible.
# local task 4 [35.8,38.4] failed: F[35.8,38.4] cove needs 1.52 m in 2.6 s, more than
# the planner's speed cap (0.6 v_max); the witness waits at cove from before 35.8 s
# (it drives at 0.5 v_max): the previous local task ends too far from the next target.
# tests/test_random_missions.py solves it and, when it says solved, judges the result twice.
name: random-26
workspace:
  box: [1.95, -2.93, 9.41, 2.66]
tau: 0.2
robot:
  model: unicycle
  start: [5.165, 0.777, -2.056296]
  v: [-0.88, 0.88]
  omega: [-1.113, 1.113]
  radius: 0.29
obstacles:
- polygon:
  - [6.399, -1.288]
  - [6.509, -1.082]
  - [6.81, -1.05]
  - [7.085, -1.166]
  - [7.023, -1.539]
  - [6.819, -1.629]
  - [6.575, -1.508]
- circle:
    center: [3.196, -1.757]
    radius: 0.418
- polygon:
  - [4.893, -2.661]
  - [4.452, -2.688]
  - [4.315, -2.113]
  - [4.46, -1.776]
  - [4.803, -1.365]
  - [5.209, -1.803]
  - [5.228, -2.282]
- box: [5.481, 2.058, 5.779, 2.428]
- polygon:
  - [3.407, -0.294]
  - [4.228, -0.417]
  - [4.389, -1.215]
  - [3.739, -1.242]
  - [3.445, -0.995]
- circle:
    center: [3.747, -0.214]
    radius: 0.175
- box: [2.36, 1.046, 2.688, 1.372]
- circle:
    center: [2.732, -0.569]
    radius: 0.676
- polygon:
  - [8.967, 2.375]
  - [9.139, 2.0]
  - [8.892, 1.873]
  - [8.508, 1.972]
  - [8.619, 2.373]
- polygon:
  - [4.16, -2.011]
  - [4.031, -1.421]
  - [4.425, -1.642]
- circle:
    center: [5.694, 1.581]
    radius: 0.349
- circle:
    center: [4.229, -2.373]
    radius: 0.476
- circle:
    center: [3.017, 1.447]
    radius: 0.379
- circle:
    center: [4.737, -2.284]
    radius: 0.565
- circle:
    center: [2.913, -1.082]
    radius: 0.196
- box: [2.993, -1.337, 3.975, -0.533]
- box: [3.175, 1.689, 3.771, 2.049]
- polygon:
  - [3.142, 0.422]
  - [3.94, 0.588]
  - [4.408, -0.437]
  - [3.742, -0.879]
  - [3.087, -0.413]
- circle:
    center: [4.568, -0.813]
    radius: 0.314
- polygon:
  - [4.604, -1.87]
  - [5.007, -1.848]
  - [5.25, -2.059]
  - [5.111, -2.376]
  - [4.664, -2.293]
- circle:
    center: [3.306, -0.828]
    radius: 0.397
- circle:
    center: [3.684, -1.363]
    radius: 0.652
regions:
  pier:
    circle:
      center: [8.724, -1.497]
      radius: 0.471
  pit:
    circle:
      center: [8.045, -0.418]
      radius: 0.685
  cove:
    polygon:
    - [7.135, 2.551]
    - [7.658, 1.823]
    - [7.038, 1.311]
    - [6.435, 1.795]
    - [6.385, 2.579]
  cove2:
    circle:
      center: [8.465, -0.271]
      radius: 0.37
  pit2:
    box: [4.245, -1.338, 4.757, -0.81]
  cove3:
    box: [2.447, -1.459, 4.235, -0.183]
  shed:
    box: [8.493, 1.261, 9.323, 1.861]
  crag:
    box: [2.896, -0.044, 3.6, 0.888]
spec: G[0,35.8] !pit2 & (!cove3 U[8.4,13.6] (pier & !pit)) & G[11.2,32.2] !crag & F[0,38.4] cove & (!shed
  U[0,47.4] cove2)
