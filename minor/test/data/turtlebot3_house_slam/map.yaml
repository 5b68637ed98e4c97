image: "map.pgm"
resolution: 0.050000
origin: [-1.850000, -3.400000, 0.000000]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
# the map frame is the base's pose at this stamp (s); map_server ignores it
first_scan_stamp: 1000.200000000

