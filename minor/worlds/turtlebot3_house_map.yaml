image: turtlebot3_house_map.pgm
resolution: 0.050000
origin: [-5.525000, -4.025000, 0.000000]
negate: 0
occupied_thresh: 0.650
free_thresh: 0.196
