# PF-TinySLAM for a Slamtec RPLIDAR A1 / A2 (12 m class).
# Sensor: Slamtec RPLIDAR A1M8; range 0.15-12 m; field of view 360 deg; 1440 beams; 5.5 Hz;
#   8000 samples/s; noise 1 % of the range to 3 m, 2 % to 5 m, 2.5 % to 12 m (2 sigma).
# Source: Slamtec RPLIDAR A1M8 data sheet. Driver: rplidar_ros (no echo reads +inf).
# Simulated by sim.launch lidar:=rplidar_a1; run on a robot with robot.launch lidar:=rplidar_a1.
# Parameters not listed keep the defaults of config/slam.yaml. Four times the LDS-01's
# beams: match_point_spacing (0.05 m) already thins them to the same map density.
max_range: 100                # m: the laser's own range_max (12 m) cuts first
no_return_clear_range: 2.0    # m
hole_width: 0.3               # m: 2 sigma at 12 m is 0.3 m
loop_min_travel: 5.0          # m
scan_queue_size: 11           # 2 s of scans at 5.5 Hz
