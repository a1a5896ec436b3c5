# 32 robots in two columns shift four rows up (the top four wrap to the bottom) as they
# cross a 20 m hall to their goals beyond a round pillar: a team figure at 32 robots.
# Why it is feasible: every start is 15.5-18 m (plus the detour round the pillar, under
# 1 m) from its goal, under 20 s at 1 m/s inside F[0,40]; starts and goals are 0.75 m apart in
# a column (0.35 m needed: radii 0.15 each and separation 0.05), the 0.6 m goals each hold
# one robot, and the rows that wrap cross the others in the open middle of the hall.
name: shift-32
version: 2
workspace: {box: [0, 0, 20, 13]}
tau: 0.1
planner: {time_limit: 600}
robots:
  r0: {start: [1.5, 1, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r1: {start: [1.5, 1.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r2: {start: [1.5, 2.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r3: {start: [1.5, 3.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r4: {start: [1.5, 4, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r5: {start: [1.5, 4.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r6: {start: [1.5, 5.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r7: {start: [1.5, 6.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r8: {start: [1.5, 7, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r9: {start: [1.5, 7.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r10: {start: [1.5, 8.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r11: {start: [1.5, 9.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r12: {start: [1.5, 10, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r13: {start: [1.5, 10.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r14: {start: [1.5, 11.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r15: {start: [1.5, 12.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r16: {start: [3, 1, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r17: {start: [3, 1.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r18: {start: [3, 2.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r19: {start: [3, 3.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r20: {start: [3, 4, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r21: {start: [3, 4.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r22: {start: [3, 5.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r23: {start: [3, 6.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r24: {start: [3, 7, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r25: {start: [3, 7.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r26: {start: [3, 8.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r27: {start: [3, 9.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r28: {start: [3, 10, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r29: {start: [3, 10.75, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r30: {start: [3, 11.5, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
  r31: {start: [3, 12.25, 0.0], v: [-1, 1], omega: [-1.5, 1.5], radius: 0.15}
separation: 0.05
obstacles:
  - {circle: {center: [10, 6.5], radius: 1.5}}
regions:
  g0: {box: [16.7, 3.7, 17.3, 4.3]}
  g1: {box: [16.7, 4.45, 17.3, 5.05]}
  g2: {box: [16.7, 5.2, 17.3, 5.8]}
  g3: {box: [16.7, 5.95, 17.3, 6.55]}
  g4: {box: [16.7, 6.7, 17.3, 7.3]}
  g5: {box: [16.7, 7.45, 17.3, 8.05]}
  g6: {box: [16.7, 8.2, 17.3, 8.8]}
  g7: {box: [16.7, 8.95, 17.3, 9.55]}
  g8: {box: [16.7, 9.7, 17.3, 10.3]}
  g9: {box: [16.7, 10.45, 17.3, 11.05]}
  g10: {box: [16.7, 11.2, 17.3, 11.8]}
  g11: {box: [16.7, 11.95, 17.3, 12.55]}
  g12: {box: [16.7, 0.7, 17.3, 1.3]}
  g13: {box: [16.7, 1.45, 17.3, 2.05]}
  g14: {box: [16.7, 2.2, 17.3, 2.8]}
  g15: {box: [16.7, 2.95, 17.3, 3.55]}
  g16: {box: [18.2, 3.7, 18.8, 4.3]}
  g17: {box: [18.2, 4.45, 18.8, 5.05]}
  g18: {box: [18.2, 5.2, 18.8, 5.8]}
  g19: {box: [18.2, 5.95, 18.8, 6.55]}
  g20: {box: [18.2, 6.7, 18.8, 7.3]}
  g21: {box: [18.2, 7.45, 18.8, 8.05]}
  g22: {box: [18.2, 8.2, 18.8, 8.8]}
  g23: {box: [18.2, 8.95, 18.8, 9.55]}
  g24: {box: [18.2, 9.7, 18.8, 10.3]}
  g25: {box: [18.2, 10.45, 18.8, 11.05]}
  g26: {box: [18.2, 11.2, 18.8, 11.8]}
  g27: {box: [18.2, 11.95, 18.8, 12.55]}
  g28: {box: [18.2, 0.7, 18.8, 1.3]}
  g29: {box: [18.2, 1.45, 18.8, 2.05]}
  g30: {box: [18.2, 2.2, 18.8, 2.8]}
  g31: {box: [18.2, 2.95, 18.8, 3.55]}
spec: >-
  F[0,40] G[0,3] r0.g0 & F[0,40] G[0,3] r1.g1 & F[0,40] G[0,3] r2.g2 & F[0,40] G[0,3] r3.g3 &
  F[0,40] G[0,3] r4.g4 & F[0,40] G[0,3] r5.g5 & F[0,40] G[0,3] r6.g6 & F[0,40] G[0,3] r7.g7 &
  F[0,40] G[0,3] r8.g8 & F[0,40] G[0,3] r9.g9 & F[0,40] G[0,3] r10.g10 & F[0,40] G[0,3] r11.g11 &
  F[0,40] G[0,3] r12.g12 & F[0,40] G[0,3] r13.g13 & F[0,40] G[0,3] r14.g14 & F[0,40] G[0,3] r15.g15 &
  F[0,40] G[0,3] r16.g16 & F[0,40] G[0,3] r17.g17 & F[0,40] G[0,3] r18.g18 & F[0,40] G[0,3] r19.g19 &
  F[0,40] G[0,3] r20.g20 & F[0,40] G[0,3] r21.g21 & F[0,40] G[0,3] r22.g22 & F[0,40] G[0,3] r23.g23 &
  F[0,40] G[0,3] r24.g24 & F[0,40] G[0,3] r25.g25 & F[0,40] G[0,3] r26.g26 & F[0,40] G[0,3] r27.g27 &
  F[0,40] G[0,3] r28.g28 & F[0,40] G[0,3] r29.g29 & F[0,40] G[0,3] r30.g30 & F[0,40] G[0,3] r31.g31
