# PF-TinySLAM for long-range 180-360 beam lasers (SICK LMS / Hokuyo UTM class,
# 30-80 m), e.g. the Radish ACES and FR079 logs:
#   slam_offline --params minor/config/long_range.yaml --bag ...
#   roslaunch minor slam_only.launch params:=$(rospack find minor)/config/long_range.yaml
# Sensor: SICK LMS291; range 0.1-80 m; field of view 180 deg; 181 beams; 75 Hz;
#   1 deg steps; 30 m at 10 % reflectivity; statistical error 1 sigma = 10 mm.
# Source: SICK LMS291 data sheet (range_min assumed). Driver: your SICK driver
# (sicktoolbox_wrapper for the LMS2xx, sick_scan for newer ones).
# Simulated by sim.launch lidar:=long_range; robot.launch lidar:=long_range.
# Parameters not listed keep the LDS-01 defaults of config/slam.yaml.
# With loop closure on, 8 particles updating every 0.1 m / 0.1 rad beat 12 every
# 0.2 m on both logs (ACES median 0.0386 -> 0.036 m) inside the speed bar of
# 1/10 of GMapping's wall time on ACES (9 s on a 2-core machine; 7.8-8.0 s).
# docs/benchmarks.md has the scores over eight seeds. Other choices that matter for such lasers, measured: on ACES a 0.1 m hole bent the
# map (2.4 m); on FR079 (with the climb on the fit alone) 30 particles with
# narrower holes and stronger blending gave 4.6 m and cutting hits at 25 m 7.4 m;
# a wider travel gate (0.3-0.4 m, 0.3 rad) broke FR079 on every seed (2.8-6.8 m).
no_return_clear_range: 2.0  # m of free space a no-return beam clears
minimum_travel_distance: 0.1
minimum_travel_heading: 0.1
particles: 8
# A 50 m laser sees the corridor 5-10 m back anyway: searching it only adds closures
# (the synthetic building: 204 accepted, 46 filter corrections with 5 m).
loop_min_travel: 10.0
scan_queue_size: 150  # 2 s of scans at 75 Hz (live only), for the burst a tf wait releases
