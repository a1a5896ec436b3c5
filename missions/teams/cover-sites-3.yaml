# Three robots cover five sites (some robot at each: task allocation), all keep out of the
# hazard h, and all are home at the end.
# Why it is feasible: by straight-line travel the cheapest split is r1: s1, s4; r2: s2;
# r3: s3, s5 (each robot at most ~10 m, 17 s at 0.6 m/s, detours round h included), well
# inside F[0,50]; from any site home is at most ~10 m (17 s), and F[50,65] G[0,5] leaves
# 15 s of window after t = 50.  h lies between the sites, never on a start or a home.
name: cover-sites-3
version: 2
workspace: {box: [0, 0, 14, 10]}
tau: 0.1
robots:
  r1: {start: [2.0, 1.0, 1.5707963267948966], v: [-1, 1], omega: [-1, 1], radius: 0.25}
  r2: {start: [7.0, 1.0, 1.5707963267948966], v: [-1, 1], omega: [-1, 1], radius: 0.25}
  r3: {start: [12.0, 1.0, 1.5707963267948966], v: [-1, 1], omega: [-1, 1], radius: 0.25}
separation: 0.1
regions:
  home1: {box: [1.3, 0.3, 2.7, 1.7]}
  home2: {box: [6.3, 0.3, 7.7, 1.7]}
  home3: {box: [11.3, 0.3, 12.7, 1.7]}
  s1: {box: [1.0, 7.0, 2.0, 8.0]}
  s2: {box: [6.5, 8.0, 7.5, 9.0]}
  s3: {box: [12.0, 7.0, 13.0, 8.0]}
  s4: {box: [3.0, 3.5, 4.0, 4.5]}
  s5: {box: [10.0, 3.5, 11.0, 4.5]}
  h: {box: [5.5, 4.0, 8.5, 6.0]}
spec: >-
  F[0,50] (r1.s1 | r2.s1 | r3.s1) & F[0,50] (r1.s2 | r2.s2 | r3.s2) &
  F[0,50] (r1.s3 | r2.s3 | r3.s3) & F[0,50] (r1.s4 | r2.s4 | r3.s4) &
  F[0,50] (r1.s5 | r2.s5 | r3.s5) &
  G[0,70] !(r1.h | r2.h | r3.h) &
  F[50,65] G[0,5] r1.home1 & F[50,65] G[0,5] r2.home2 & F[50,65] G[0,5] r3.home3
