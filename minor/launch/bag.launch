<!-- Replay a bag (rosbag play &#45;&#45;clock) into PF-TinySLAM, with rviz.
     The node stays up when the bag ends: call ~save_map / ~save_trajectory then,
     or stop with Ctrl-C, which saves map and trajectory to map_file. The bag's
     tf reaches /tf through tf_relay, which drops any map -> odom recorded with
     it (a run recorded with minor), and /use_sim_time goes back to false on exit. -->
<launch>
  <arg name="bag" default="" doc="the bag file to play (required: bag:=FILE)"/>
  <arg name="rate" default="1.0" doc="playback rate"/>
  <arg name="start" default="0" doc="seconds into the bag to start at"/>
  <arg name="rviz" default="true" doc="start rviz"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic in the bag"/>
  <arg name="base_frame" default="unset" doc="robot base frame in the bag's tf; unset: the params file's (the laser's parent when it is not in tf)"/>
  <arg name="odom_frame" default="unset" doc="odometry frame in the bag's tf; unset: the params file's"/>
  <arg name="map_frame" default="unset" doc="frame of the map; unset: the params file's (map)"/>
  <arg name="use_odom" default="unset" doc="true/false: use odometry; unset: the params file's"/>
  <arg name="particles" default="unset" doc="number of particles; unset: the params file's"/>
  <arg name="seed" default="unset" doc="random seed; unset: the params file's"/>
  <arg name="map_file" default="unset" doc="base path of the saved map and trajectory; unset: the params file's (~/minor_map)"/>
  <arg name="save_map_on_exit" default="true" doc="save map and trajectory to map_file when the launch stops"/>

  <param name="/use_sim_time" value="true"/>
  <!-- Not required: the bag ending must not take the node (and its map) with it. -->
  <node pkg="rosbag" type="play" name="player" output="screen"
        args="--clock -d 1 -s $(arg start) -r $(arg rate) $(arg bag)">
    <remap from="/tf" to="bag/tf"/>
    <remap from="/tf_static" to="bag/tf_static"/>
  </node>
  <arg name="relay_map_frame" value="$(eval 'map' if arg('map_frame') in ('', 'unset') else arg('map_frame'))"/>
  <node pkg="minor" type="tf_relay" name="tf_relay" output="screen">
    <param name="map_frame" value="$(arg relay_map_frame)"/>
    <param name="reset_use_sim_time" value="true"/>
  </node>

  <include file="$(find minor)/launch/slam_only.launch">
    <arg name="params" value="$(arg params)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="odom_frame" value="$(arg odom_frame)"/>
    <arg name="map_frame" value="$(arg map_frame)"/>
    <arg name="use_odom" value="$(arg use_odom)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="save_map_on_exit" value="$(arg save_map_on_exit)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find minor)/rviz/slam.rviz"/>
</launch>
