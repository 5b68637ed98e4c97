# PF-TinySLAM for the ROBOTIS LDS-02 (LD08), on TurtleBot3 burgers sold since 2021.
# Sensor: ROBOTIS LDS-02; range 0.16-8 m; field of view 360 deg; 360 beams; 5 Hz;
#   noise +-10 mm to 0.3 m, +-3 % to 6 m, +-5 % to 8 m (taken as 2 sigma).
# Source: ROBOTIS e-Manual, LDS-02 specifications. Driver: ld08_driver.
# Simulated by sim.launch lidar:=lds02; run on a robot with robot.launch lidar:=lds02.
# Parameters not listed keep the defaults of config/slam.yaml (made for the LDS-01):
# the same beam count and rate, and at 8 m the noise (2 sigma 0.4 m at 5 %) is still
# mostly inside the hole; the only laser-bound values are spelled out at their defaults.
max_range: 100                # m: the laser's own range_max (8 m) cuts first
no_return_clear_range: 2.0    # m of free space a no-return beam clears
hole_width: 0.3               # m
loop_min_travel: 5.0          # m
scan_queue_size: 10           # 2 s of scans at 5 Hz
