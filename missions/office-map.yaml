# An office floor (20 m x 12 m) given as an occupancy-grid map (ROS map_server format, PGM at
# 0.05 m per cell, drawn by maps/make_office.py): a corridor with four offices north and three
# rooms south, 1.2 m doors, a desk row, a meeting table, a diagonal cabinet row, and an
# unmapped store room (unknown cells count as obstacles).  A robot of radius 0.2 m:
#   - keep out of the server room until the printer at the corridor's east end is reached;
#   - reach the meeting table's side within [30,60] s and stay there for 5 s (F G);
#   - then the kitchen (south) within [70,100] s and a desk (north-west) within [100,130] s.
name: office-map
workspace: {box: [0, 0, 20, 12]}
tau: 0.1
robot:
  start: [1.0, 6.0, 0.0]
  v: [-1.5, 1.5]
  radius: 0.2
obstacles:
  - {occupancy: maps/office.yml}
regions:
  printer: {box: [18.0, 5.4, 19.2, 6.6]}
  server: {box: [18.2, 0.5, 19.4, 1.5]}
  meeting: {box: [12.0, 7.8, 13.2, 8.7]}
  kitchen: {box: [9.0, 1.0, 10.5, 2.5]}
  desk: {box: [3.0, 8.2, 4.0, 9.0]}
spec: >-
  (!server U[0,30] printer) & F[30,60] G[0,5] meeting & F[70,100] kitchen & F[100,130] desk
planner: {time_limit: 120}
