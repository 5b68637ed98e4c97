<!-- PF-TinySLAM on a real robot or a bag: the slam node (named "minor", as in the
     report) and the report's static map -> map1 transform. No simulator.
     Node parameters come from `params`; an argument left empty leaves the file's
     value (or the node's default) alone, one given overrides it. -->
<launch>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic to map from"/>
  <arg name="base_frame" default="" doc="robot base frame (REP 105); empty: the params file's"/>
  <arg name="odom_frame" default="" doc="odometry frame, map->odom is published; empty: the params file's"/>
  <arg name="map_frame" default="" doc="frame of the map; empty: the params file's (map)"/>
  <arg name="use_odom" default="" doc="true/false: use odometry from tf; empty: the params file's"/>
  <arg name="particles" default="" doc="number of particles; empty: the params file's"/>
  <arg name="seed" default="" doc="random seed; empty: the params file's"/>
  <arg name="map_file" default="" doc="base path written by ~save_map; empty: the params file's (~/minor_map)"/>
  <arg name="save_map_on_exit" default="" doc="true/false: save map and trajectory on shutdown; empty: the params file's"/>
  <arg name="state" default="" doc="saved state to resume mapping from (sets state_file); empty: the params file's (a new map)"/>
  <arg name="use_sim_time" default="" doc="true/false: set /use_sim_time (true for a bag played with --clock); empty: leave it"/>

  <param if="$(eval arg('use_sim_time') != '')" name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="minor" type="slam_node" name="minor" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param if="$(eval arg('base_frame') != '')" name="base_frame" value="$(arg base_frame)"/>
    <param if="$(eval arg('odom_frame') != '')" name="odom_frame" value="$(arg odom_frame)"/>
    <param if="$(eval arg('map_frame') != '')" name="map_frame" value="$(arg map_frame)"/>
    <param if="$(eval arg('use_odom') != '')" name="use_odom" value="$(arg use_odom)"/>
    <param if="$(eval arg('particles') != '')" name="particles" value="$(arg particles)"/>
    <param if="$(eval arg('seed') != '')" name="seed" value="$(arg seed)"/>
    <param if="$(eval arg('map_file') != '')" name="map_file" value="$(arg map_file)"/>
    <param if="$(eval arg('save_map_on_exit') != '')" name="save_map_on_exit" value="$(arg save_map_on_exit)"/>
    <param if="$(eval arg('state') != '')" name="state_file" value="$(arg state)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>

  <!-- The report's static map -> map1 transform (identity). -->
  <arg name="map1_parent" value="$(eval arg('map_frame') or 'map')"/>
  <node pkg="minor" type="static_transform" name="map_to_map1"
        args="0 0 0 0 0 0 $(arg map1_parent) map1"/>
</launch>
