<!-- Localization in a saved map: the localization node, which serves `map` itself
     (no map_server), publishes map->odom and `pose` (where amcl_pose is expected),
     and finds the robot by a global search when no initial pose is given.
       roslaunch minor localize.launch map:=FILE.yaml
     Scan, motion-model and matcher parameters come from `params` (mapping's). -->
<launch>
  <arg name="map" doc="the map's YAML file (minor's save, or any map_server map)"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic to localize with"/>
  <arg name="base_frame" default="" doc="robot base frame (REP 105); empty: the params file's"/>
  <arg name="odom_frame" default="" doc="odometry frame, map->odom is published; empty: the params file's"/>
  <arg name="initial_pose_x" default="" doc="start pose x (m); empty: a global search"/>
  <arg name="initial_pose_y" default="" doc="start pose y (m)"/>
  <arg name="initial_pose_a" default="" doc="start pose yaw (rad)"/>
  <arg name="use_sim_time" default="" doc="true/false: set /use_sim_time; empty: leave it"/>

  <param if="$(eval arg('use_sim_time') != '')" name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="minor" type="localization_node" name="minor_localization" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="map" value="$(arg map)"/>
    <param if="$(eval arg('base_frame') != '')" name="base_frame" value="$(arg base_frame)"/>
    <param if="$(eval arg('odom_frame') != '')" name="odom_frame" value="$(arg odom_frame)"/>
    <param if="$(eval arg('initial_pose_x') != '')" name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param if="$(eval arg('initial_pose_y') != '')" name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param if="$(eval arg('initial_pose_a') != '')" name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>
</launch>
