# PF-TinySLAM for long-range 180-360 beam lasers (SICK LMS / Hokuyo UTM class,
# centimetre range noise, 30-80 m), e.g. the Radish ACES and FR079 logs:
#   slam_offline --params minor/config/long_range.yaml --bag ...
#   roslaunch minor slam_only.launch params:=$(rospack find minor)/config/long_range.yaml
# Only what differs from the LDS-01 defaults (config/slam.yaml) is listed; every
# other parameter keeps its default.
particles: 30
# Centimetre noise: a narrower hole keeps walls sharp, a stronger blend trusts each scan.
hole_width: 0.15
map_quality: 0.2
# Beyond 25 m, angular noise moves end points by more than the hole; far hits only
# clear free space, and no-return beams clear 8 m.
max_range: 25.0
no_return_clear_range: 8.0
