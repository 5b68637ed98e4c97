"""Stage-free TurtleBot3 burger simulator with an emulated lidar (no ROS imports).

One concept per module:
  world      world files (YAML) -> validated geometry; ground-truth map rasteriser
  raycast    vectorised ray casting against segments and circles
  robot      burger constants, differential-drive kinematics, wheel odometry
  lidars     the lidar profiles (data-sheet figures) and their model: beam geometry,
             rate, range noise, dropouts, no-echo
  lds01      the LDS-01 profile under its historical names
  simulator  the fixed-step simulation tying them together (what sim_node runs)
  autodrive  a route follower for headless runs and tests

The rospy node is scripts/sim_node; nothing here needs a ROS master.
"""
