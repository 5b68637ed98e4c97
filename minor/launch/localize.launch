<!-- Localization in a saved map: the localization node, which serves `map` itself
     (no map_server), publishes map->odom and `pose` (where amcl_pose is expected),
     and finds the robot by a global search when no initial pose is given.
       roslaunch minor localize.launch map:=FILE.yaml
     Scan, motion-model and matcher parameters come from `params` (mapping's). -->
<launch>
  <arg name="map" doc="the map's YAML file (minor's save, or any map_server map)"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic to localize with"/>
  <arg name="base_frame" default="unset" doc="robot base frame (REP 105); unset: the params file's"/>
  <arg name="odom_frame" default="unset" doc="odometry frame, map->odom is published; unset: the params file's"/>
  <arg name="initial_pose_x" default="unset" doc="start pose x (m); unset: a global search"/>
  <arg name="initial_pose_y" default="unset" doc="start pose y (m); unset: a global search"/>
  <arg name="initial_pose_a" default="unset" doc="start pose yaw (rad); unset: a global search"/>
  <arg name="use_sim_time" default="unset" doc="true/false: set /use_sim_time; unset: leave it"/>

  <param if="$(eval arg('use_sim_time') not in ('', 'unset'))" name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="minor" type="localization_node" name="minor_localization" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="map" value="$(arg map)"/>
    <param if="$(eval arg('base_frame') not in ('', 'unset'))" name="base_frame" value="$(arg base_frame)"/>
    <param if="$(eval arg('odom_frame') not in ('', 'unset'))" name="odom_frame" value="$(arg odom_frame)"/>
    <param if="$(eval arg('initial_pose_x') not in ('', 'unset'))" name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param if="$(eval arg('initial_pose_y') not in ('', 'unset'))" name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param if="$(eval arg('initial_pose_a') not in ('', 'unset'))" name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>
</launch>
