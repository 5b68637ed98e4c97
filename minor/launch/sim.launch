<!-- The Stage-free TurtleBot3 burger simulator with its LDS-01 lidar. -->
<launch>
  <arg name="world" default="turtlebot3_world"
       doc="world name in minor/worlds (turtlebot3_world, turtlebot3_house, room, corridor_loop) or a YAML path"/>
  <arg name="use_sim_time" default="false" doc="publish /clock and run on simulated time"/>
  <arg name="speed" default="1.0" doc="simulated seconds per wall second (with use_sim_time)"/>
  <arg name="scan_rate" default="5.0" doc="LDS-01 scan rate (Hz)"/>
  <arg name="angle_convention" default="report" doc="report (first beam at -pi) or driver (0..2pi)"/>
  <arg name="no_echo" default="zero" doc="no-echo beams as the real driver (zero) or Gazebo (inf)"/>
  <arg name="odom_noise_trans" default="0.03" doc="odometry translation slip: std = k sqrt(distance) (m/sqrt(m))"/>
  <arg name="odom_noise_rot" default="0.03" doc="odometry rotation slip: std = k sqrt(rotation) (rad/sqrt(rad))"/>
  <arg name="range_noise" default="true" doc="LDS-01 data-sheet range noise"/>
  <arg name="sweep_skew" default="true" doc="cast each beam from the pose at its own time"/>
  <arg name="seed" default="-1" doc="random seed of the noise (-1: random)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="minor" type="sim_node" name="sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="scan_rate" value="$(arg scan_rate)"/>
    <param name="angle_convention" value="$(arg angle_convention)"/>
    <param name="no_echo" value="$(arg no_echo)"/>
    <param name="odom_noise_trans" value="$(arg odom_noise_trans)"/>
    <param name="odom_noise_rot" value="$(arg odom_noise_rot)"/>
    <param name="range_noise" value="$(arg range_noise)"/>
    <param name="sweep_skew" value="$(arg sweep_skew)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>
