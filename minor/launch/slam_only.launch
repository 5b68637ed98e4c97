<!-- PF-TinySLAM on a real robot or a bag: the slam node (named "minor", as in the
     report) and the report's static map -> map1 transform. No simulator. -->
<launch>
  <arg name="scan_topic" default="scan" doc="LaserScan topic to map from"/>
  <arg name="base_frame" default="base_footprint" doc="robot base frame (REP 105)"/>
  <arg name="odom_frame" default="odom" doc="odometry frame; map->odom is published"/>
  <arg name="map_frame" default="map" doc="frame of the map"/>
  <arg name="use_odom" default="true" doc="use odometry from tf; false maps on scans alone"/>
  <arg name="particles" default="10" doc="number of particles"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="map_file" default="$(env HOME)/minor_map" doc="base path written by ~save_map"/>
  <arg name="save_map_on_exit" default="false" doc="save the map to map_file on shutdown"/>

  <node pkg="minor" type="slam_node" name="minor" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="use_odom" value="$(arg use_odom)"/>
    <param name="particles" value="$(arg particles)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="save_map_on_exit" value="$(arg save_map_on_exit)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>

  <!-- The report's static map -> map1 transform (identity). -->
  <node pkg="minor" type="static_transform" name="map_to_map1"
        args="0 0 0 0 0 0 $(arg map_frame) map1"/>
</launch>
