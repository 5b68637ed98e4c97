# PF-TinySLAM defaults for a TurtleBot3 burger with an LDS-01 (360 beams, 3.5 m).
# Exactly the node's built-in defaults (tools/gen_params.sh writes this file; a test
# checks that it, the code and the README agree).
map_frame: map
odom_frame: odom
base_frame: base_footprint
use_odom: true
particles: 10
resolution: 0.05
seed: 0
threads: 0
sigma_xy: 0.045
sigma_theta: 20
max_iterations: 1000
failures_before_halving: 50
max_halvings: 4
hole_width: 0.3
map_quality: 0.1
no_return_quality: 0.05
max_range: 0
no_return_clear_range: 2
match_point_spacing: 0.05
resample_threshold: 0.5
likelihood_temperature: 10
odom_alpha1: 0.1
odom_alpha2: 0.05
odom_alpha3: 0.1
odom_alpha4: 0.02
minimum_travel_distance: 0
minimum_travel_heading: 0
map_update_interval: 2
transform_publish_period: 0.05
transform_tolerance: 0.1
scan_queue_size: 2
map_file: minor_map
save_map_on_exit: false
