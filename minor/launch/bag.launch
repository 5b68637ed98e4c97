<!-- Replay a bag (rosbag play &#45;&#45;clock) into PF-TinySLAM, with rviz. -->
<launch>
  <arg name="bag" default="" doc="the bag file to play (required: bag:=FILE)"/>
  <arg name="rate" default="1.0" doc="playback rate"/>
  <arg name="rviz" default="true" doc="start rviz"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic in the bag"/>
  <arg name="base_frame" default="base_footprint" doc="robot base frame in the bag's tf"/>
  <arg name="odom_frame" default="odom" doc="odometry frame in the bag's tf"/>
  <arg name="use_odom" default="true" doc="use odometry; false maps on scans alone"/>
  <arg name="particles" default="10" doc="number of particles"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock -r $(arg rate) $(arg bag)"/>

  <include file="$(find minor)/launch/slam_only.launch">
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="odom_frame" value="$(arg odom_frame)"/>
    <arg name="use_odom" value="$(arg use_odom)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="params" value="$(arg params)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find minor)/rviz/slam.rviz"/>
</launch>
