# PF-TinySLAM for a Slamtec RPLIDAR S1 / S2 (30-40 m class, time of flight).
# Sensor: Slamtec RPLIDAR S1; range 0.1-40 m; field of view 360 deg; 920 beams; 10 Hz;
#   9200 samples/s; 10 m on black surfaces; noise +-50 mm (2 sigma).
# Source: Slamtec RPLIDAR S1 data sheet. Driver: rplidar_ros (serial_baudrate 256000).
# Simulated by sim.launch lidar:=rplidar_s1; run on a robot with robot.launch lidar:=rplidar_s1.
# Parameters not listed keep the defaults of config/slam.yaml.
max_range: 100                # m: the laser's own range_max (40 m) cuts first
no_return_clear_range: 2.0    # m: black surfaces give no echo beyond 10 m, so a
                              #   no-return is not free space far out
hole_width: 0.3               # m
# A 40 m laser sees the corridor 5-10 m back anyway: searching it only adds closures
# (as config/long_range.yaml).
loop_min_travel: 10.0         # m
scan_queue_size: 20           # 2 s of scans at 10 Hz
