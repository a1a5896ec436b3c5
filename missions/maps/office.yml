# ROS map_server / nav2 map of a 20 m x 12 m office floor (drawn by make_office.py);
# named .yml so that `stlctl batch missions/` (which collects *.yaml) does not take it for a mission
image: office.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
occupied_thresh: 0.65
free_thresh: 0.196
negate: 0
mode: trinary
