# PF-TinySLAM for long-range 180-360 beam lasers (SICK LMS / Hokuyo UTM class,
# 30-80 m), e.g. the Radish ACES and FR079 logs:
#   slam_offline --params minor/config/long_range.yaml --bag ...
#   roslaunch minor slam_only.launch params:=$(rospack find minor)/config/long_range.yaml
# Parameters not listed keep the LDS-01 defaults of config/slam.yaml. Measured
# (README, Accuracy): the defaults give FR079 0.040 m and ACES 0.067 m; on FR079
# (with the climb on the fit alone) 30 particles with narrower holes and stronger
# blending gave 4.6 m and cutting hits at 25 m gave 7.4 m; on ACES a 0.1 m hole
# bent the map (2.4 m). So this file keeps the defaults and states the choices
# that matter for such lasers:
max_range: 0.0              # m; 0 uses the laser's own range_max for hits
no_return_clear_range: 2.0  # m of free space a no-return beam clears
minimum_travel_distance: 0.2
minimum_travel_heading: 0.2
particles: 10
