# PF-TinySLAM for a Hokuyo UTM-30LX (30 m, 270 deg, 40 Hz).
# Sensor: Hokuyo UTM-30LX; range 0.1-30 m; field of view 270 deg; 1081 beams; 40 Hz;
#   0.25 deg steps (1440 a turn); noise +-30 mm to 10 m, +-50 mm to 30 m (2 sigma).
# Source: Hokuyo UTM-30LX data sheet. Driver: urg_node.
# Simulated by sim.launch lidar:=utm30lx; run on a robot with robot.launch lidar:=utm30lx.
# Parameters not listed keep the defaults of config/slam.yaml. At 40 Hz most scans
# fall between two filter updates (the travel gate), and are cheap.
max_range: 100                # m: the laser's own range_max (30 m) cuts first
no_return_clear_range: 2.0    # m
hole_width: 0.3               # m
# A 30 m laser sees the corridor 5-10 m back anyway (as config/long_range.yaml).
loop_min_travel: 10.0         # m
scan_queue_size: 80           # 2 s of scans at 40 Hz
