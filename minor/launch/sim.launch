<!-- The Stage-free TurtleBot3 burger simulator with one of the emulated lidars
     (minor/src/minor/sim/lidars.py; LDS-01 by default). -->
<launch>
  <arg name="world" default="turtlebot3_world"
       doc="world name in minor/worlds (turtlebot3_world, turtlebot3_house, room, corridor_loop) or a YAML path"/>
  <arg name="lidar" default="lds01"
       doc="lidar profile: lds01, lds02, rplidar_a1, rplidar_s1, urg04lx, utm30lx, long_range"/>
  <arg name="use_sim_time" default="false" doc="publish /clock and run on simulated time"/>
  <arg name="speed" default="1.0" doc="simulated seconds per wall second (with use_sim_time)"/>
  <arg name="scan_rate" default="unset" doc="scan rate (Hz); unset: the lidar profile's (5.0 for the LDS-01)"/>
  <arg name="angle_convention" default="report" doc="report (a 360 deg lidar's first beam at -pi) or driver (0..2pi)"/>
  <arg name="no_echo" default="unset" doc="no-echo beams read zero or inf; unset: as the profile's driver (zero for the LDS-01)"/>
  <arg name="odom_noise_trans" default="0.03" doc="odometry translation slip: std = k sqrt(distance) (m/sqrt(m))"/>
  <arg name="odom_noise_rot" default="0.03" doc="odometry rotation slip: std = k sqrt(rotation) (rad/sqrt(rad))"/>
  <arg name="range_noise" default="true" doc="the lidar's data-sheet range noise"/>
  <arg name="dropouts" default="true" doc="no echo from dark and far surfaces, as the profile says (none for the LDS-01)"/>
  <arg name="sweep_skew" default="true" doc="cast each beam from the pose at its own time"/>
  <arg name="seed" default="-1" doc="random seed of the noise (-1: random)"/>
  <arg name="start_x" default="unset" doc="start x in the world frame (m); unset: the world file's"/>
  <arg name="start_y" default="unset" doc="start y in the world frame (m); unset: the world file's"/>
  <arg name="start_yaw" default="unset" doc="start yaw in the world frame (rad); unset: the world file's"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="minor" type="sim_node" name="sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="lidar" value="$(arg lidar)"/>
    <param name="speed" value="$(arg speed)"/>
    <param if="$(eval arg('scan_rate') not in ('', 'unset'))" name="scan_rate" value="$(arg scan_rate)"/>
    <param name="angle_convention" value="$(arg angle_convention)"/>
    <param if="$(eval arg('no_echo') not in ('', 'unset'))" name="no_echo" value="$(arg no_echo)" type="str"/>
    <param name="odom_noise_trans" value="$(arg odom_noise_trans)"/>
    <param name="odom_noise_rot" value="$(arg odom_noise_rot)"/>
    <param name="range_noise" value="$(arg range_noise)"/>
    <param name="dropouts" value="$(arg dropouts)"/>
    <param name="sweep_skew" value="$(arg sweep_skew)"/>
    <param name="seed" value="$(arg seed)"/>
    <param if="$(eval arg('start_x') not in ('', 'unset'))" name="start_x" value="$(arg start_x)"/>
    <param if="$(eval arg('start_y') not in ('', 'unset'))" name="start_y" value="$(arg start_y)"/>
    <param if="$(eval arg('start_yaw') not in ('', 'unset'))" name="start_yaw" value="$(arg start_yaw)"/>
  </node>
</launch>
