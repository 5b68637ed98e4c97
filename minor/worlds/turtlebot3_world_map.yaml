image: turtlebot3_world_map.pgm
resolution: 0.050000
origin: [-3.125000, -2.825000, 0.000000]
negate: 0
occupied_thresh: 0.650
free_thresh: 0.196
