"""Stage-free TurtleBot3 burger simulator with an LDS-01 lidar (no ROS imports).

One concept per module:
  world      world files (YAML) -> validated geometry; ground-truth map rasteriser
  raycast    vectorised ray casting against segments and circles
  robot      burger constants, differential-drive kinematics, wheel odometry
  lds01      the LDS-01 lidar model (beam geometry, range noise, no-echo)
  simulator  the fixed-step simulation tying them together (what sim_node runs)
  autodrive  a route follower for headless runs and tests

The rospy node is scripts/sim_node; nothing here needs a ROS master.
"""
