# PF-TinySLAM for a Hokuyo URG-04LX (4 m, 240 deg).
# Sensor: Hokuyo URG-04LX; range 0.06-4.095 m; field of view 240 deg; 682 beams; 10 Hz;
#   0.352 deg steps (1024 a turn); noise +-30 mm to 1 m, +-3 % of the range above (2 sigma).
# Source: Hokuyo URG-04LX data sheet (guaranteed range, white paper). Driver: urg_node.
# Simulated by sim.launch lidar:=urg04lx; run on a robot with robot.launch lidar:=urg04lx.
# Parameters not listed keep the defaults of config/slam.yaml: a 4 m laser is the
# LDS-01's class, with 120 deg blind behind the robot.
max_range: 100                # m: the laser's own range_max (4.095 m) cuts first
no_return_clear_range: 2.0    # m
hole_width: 0.3               # m
loop_min_travel: 5.0          # m
scan_queue_size: 20           # 2 s of scans at 10 Hz
