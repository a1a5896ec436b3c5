# Wide random mission seed 223 (tests/randmission.py: random_case(223, wide=True)), kept
# from benchmarks/bench_random.py --wide (issue 22): feasible (the generator's stop-and-turn
# witness is accepted by `stlctl check`), but `solve` gave up: IPOPT found all 4 plans
# infeasible in the first steps.  The robot turns at 0.53 rad/s and reverses at its full
# speed, so its plans had no holds at corners (only robots that cannot reverse at the cap
# turned in place before each edge); its first corner, 1.5 rad, comes right after the start.
# Since every robot slower than SLOW_TURN_REVERSING (0.7 rad/s) turns before each edge (the
# lesser way), the first plan solves (1.1 s CPU).  (1 rad/s was tried before and made wide
# seed 158 take 125 IPOPT iterations instead of 15; at 0.7 rad/s seed 158 took 6.1 s CPU
# against 3.5 s, and 46 of 46 wide missions with such robots solved, against 44.)
name: random-223
workspace:
  box:
  - 2.84
  - -1.78
  - 15.24
  - 7.47
tau: 0.15
robot:
  model: unicycle
  start:
  - 13.885
  - 3.597
  - -0.340493
  v:
  - -1.74
  - 1.74
  omega:
  - -0.528
  - 0.528
  radius: 0.24
obstacles:
- box:
  - 5.035
  - 6.364
  - 5.675
  - 7.244
- circle:
    center:
    - 5.468
    - -1.097
    radius: 0.477
- box:
  - 4.089
  - 1.975
  - 4.563
  - 2.861
- box:
  - 3.031
  - 3.718
  - 3.913
  - 4.596
- circle:
    center:
    - 13.291
    - 4.559
    radius: 0.187
- polygon:
  - - 12.421
    - 5.613
  - - 13.216
    - 5.615
  - - 13.038
    - 4.939
- box:
  - 5.858
  - 5.849
  - 7.12
  - 7.283
- circle:
    center:
    - 7.508
    - -1.324
    radius: 0.262
- polygon:
  - - 10.987
    - 2.116
  - - 10.966
    - 2.556
  - - 11.352
    - 3.073
  - - 11.836
    - 2.672
  - - 11.483
    - 2.287
- box:
  - 5.24
  - 5.28
  - 5.736
  - 5.684
- polygon:
  - - 4.793
    - 6.874
  - - 4.814
    - 7.225
  - - 5.055
    - 7.372
  - - 5.226
    - 7.119
  - - 5.111
    - 6.806
- box:
  - 8.356
  - 4.993
  - 10.194
  - 5.737
- box:
  - 8.431
  - 3.631
  - 9.145
  - 5.225
- circle:
    center:
    - 12.55
    - 5.995
    radius: 0.242
- box:
  - 13.861
  - 5.994
  - 14.045
  - 6.182
- polygon:
  - - 8.9
    - 1.045
  - - 9.091
    - 0.989
  - - 10.974
    - 7.44
  - - 10.766
    - 7.44
- polygon:
  - - 8.737
    - 0.488
  - - 8.084
    - -1.75
  - - 8.291
    - -1.75
  - - 8.928
    - 0.432
- polygon:
  - - 13.211
    - 2.834
  - - 13.306
    - 3.039
  - - 3.831
    - 7.44
  - - 3.295
    - 7.44
- polygon:
  - - 13.737
    - 2.589
  - - 15.21
    - 1.905
  - - 15.21
    - 2.154
  - - 13.832
    - 2.794
regions:
  mill:
    circle:
      center:
      - 12.092
      - -0.271
      radius: 0.96
  vault:
    circle:
      center:
      - 7.771
      - 0.738
      radius: 0.826
  deck:
    box:
    - 4.768
    - 4.235
    - 6.749
    - 5.864
  cliff:
    circle:
      center:
      - 14.022
      - 6.812
      radius: 0.355
  moat:
    circle:
      center:
      - 6.142
      - -0.069
      radius: 0.471
  den:
    box:
    - 11.167
    - 2.597
    - 11.789
    - 3.391
spec: F[0,14.4] mill & F[78.3,99] moat & G[24.45,122.55] F[0,27.3] (cliff | deck)
  & F[26.1,46.8] moat & (!den U[0,29.1] vault) & F[52.2,72.9] moat & F[104.4,125.1]
  moat
