<!-- PF-TinySLAM on a real robot or a bag: the slam node (named "minor", as in the
     report) and the report's static map -> map1 transform. No simulator.
     Node parameters come from `params`; an argument left unset (or empty) leaves the file's
     value (or the node's default) alone, one given overrides it. -->
<launch>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic to map from"/>
  <arg name="base_frame" default="unset" doc="robot base frame (REP 105); unset: the params file's"/>
  <arg name="odom_frame" default="unset" doc="odometry frame, map->odom is published; unset: the params file's"/>
  <arg name="map_frame" default="unset" doc="frame of the map; unset: the params file's (map)"/>
  <arg name="use_odom" default="unset" doc="true/false: use odometry from tf; unset: the params file's"/>
  <arg name="particles" default="unset" doc="number of particles; unset: the params file's"/>
  <arg name="seed" default="unset" doc="random seed; unset: the params file's"/>
  <arg name="map_file" default="unset" doc="base path written by ~save_map; unset: the params file's (~/minor_map)"/>
  <arg name="save_map_on_exit" default="unset" doc="true/false: save map and trajectory on shutdown; unset: the params file's"/>
  <arg name="state" default="unset" doc="saved state to resume mapping from (sets state_file); unset: the params file's (a new map)"/>
  <arg name="resume_pose" default="unset" doc="with state: X,Y,YAW (m, m, rad) where the robot stands in the loaded map; unset: the saved pose if the first scan fits there, else found by a global search"/>
  <arg name="use_sim_time" default="unset" doc="true/false: set /use_sim_time (true for a bag played with --clock); unset: leave it"/>

  <param if="$(eval arg('use_sim_time') not in ('', 'unset'))" name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="minor" type="slam_node" name="minor" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param if="$(eval arg('base_frame') not in ('', 'unset'))" name="base_frame" value="$(arg base_frame)"/>
    <param if="$(eval arg('odom_frame') not in ('', 'unset'))" name="odom_frame" value="$(arg odom_frame)"/>
    <param if="$(eval arg('map_frame') not in ('', 'unset'))" name="map_frame" value="$(arg map_frame)"/>
    <param if="$(eval arg('use_odom') not in ('', 'unset'))" name="use_odom" value="$(arg use_odom)"/>
    <param if="$(eval arg('particles') not in ('', 'unset'))" name="particles" value="$(arg particles)"/>
    <param if="$(eval arg('seed') not in ('', 'unset'))" name="seed" value="$(arg seed)"/>
    <param if="$(eval arg('map_file') not in ('', 'unset'))" name="map_file" value="$(arg map_file)"/>
    <param if="$(eval arg('save_map_on_exit') not in ('', 'unset'))" name="save_map_on_exit" value="$(arg save_map_on_exit)"/>
    <param if="$(eval arg('state') not in ('', 'unset'))" name="state_file" value="$(arg state)"/>
    <param if="$(eval arg('resume_pose') not in ('', 'unset'))" name="resume_pose" type="str" value="$(arg resume_pose)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>

  <!-- The report's static map -> map1 transform (identity). -->
  <arg name="map1_parent" value="$(eval 'map' if arg('map_frame') in ('', 'unset') else arg('map_frame'))"/>
  <node pkg="minor" type="static_transform" name="map_to_map1"
        args="0 0 0 0 0 0 $(arg map1_parent) map1"/>
</launch>
