image: corridor_loop_map.pgm
resolution: 0.050000
origin: [-8.025000, -6.025000, 0.000000]
negate: 0
occupied_thresh: 0.650
free_thresh: 0.196
