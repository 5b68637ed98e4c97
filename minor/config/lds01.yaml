# PF-TinySLAM for the ROBOTIS LDS-01 (HLS-LFCD2), the TurtleBot3's laser until 2021.
# Sensor: ROBOTIS LDS-01; range 0.12-3.5 m; field of view 360 deg; 360 beams; 5 Hz;
#   noise +-15 mm below 0.5 m, +-5 % from 0.5 m (taken as 2 sigma).
# Source: ROBOTIS e-Manual, LDS-01 specifications. Driver: hls_lfcd_lds_driver.
# Simulated by sim.launch lidar:=lds01; run on a robot with robot.launch lidar:=lds01.
# The node's defaults (config/slam.yaml) are made for this laser: this file only
# spells out, at their default values, the parameters a laser decides.
max_range: 100                # m: the laser's own range_max (3.5 m) cuts first
no_return_clear_range: 2.0    # m of free space a no-return beam clears
hole_width: 0.3               # m: wider than 2 sigma at 3.5 m (0.175 m)
loop_min_travel: 5.0          # m: a 3.5 m laser sees little of the path behind
scan_queue_size: 10           # 2 s of scans at 5 Hz, for the burst a tf wait releases
