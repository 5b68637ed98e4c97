<!-- Headless demo: simulator on simulated time + autodrive around the world's
     route + PF-TinySLAM, then the map, trajectory and a scored report in `out`. -->
<launch>
  <arg name="world" default="turtlebot3_world" doc="simulated world (see sim.launch)"/>
  <arg name="out" default="$(env HOME)/minor_demo" doc="output folder"/>
  <arg name="lidar" default="lds01" doc="simulated lidar profile (see sim.launch); pair it with params:=its config file"/>
  <arg name="particles" default="unset" doc="number of particles; unset: the params file's (10)"/>
  <arg name="use_odom" default="unset" doc="true/false: use odometry; unset: the params file's (true)"/>
  <arg name="speed" default="3.0" doc="simulated seconds per wall second"/>
  <arg name="loops" default="1" doc="laps of the route"/>
  <arg name="seed" default="1" doc="simulator noise seed"/>
  <arg name="odom_noise_trans" default="0.03" doc="odometry translation slip (m/sqrt(m))"/>
  <arg name="odom_noise_rot" default="0.03" doc="odometry rotation slip (rad/sqrt(rad))"/>
  <arg name="range_noise" default="true" doc="LDS-01 data-sheet range noise"/>
  <arg name="sweep_skew" default="true" doc="beams cast along the sweep"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="record" default="false" doc="also record a bag of the run (the simulator's topics, not minor's outputs)"/>
  <arg name="bag_file" default="$(arg out)/run.bag" doc="where record writes (its folder must exist)"/>
  <arg name="stop_when_done" default="true" doc="shut the launch down once the run is scored"/>

  <include file="$(find minor)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="lidar" value="$(arg lidar)"/>
    <arg name="use_sim_time" value="true"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="odom_noise_trans" value="$(arg odom_noise_trans)"/>
    <arg name="odom_noise_rot" value="$(arg odom_noise_rot)"/>
    <arg name="range_noise" value="$(arg range_noise)"/>
    <arg name="sweep_skew" value="$(arg sweep_skew)"/>
  </include>

  <include file="$(find minor)/launch/slam_only.launch">
    <arg name="use_odom" value="$(arg use_odom)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="params" value="$(arg params)"/>
    <arg name="map_file" value="$(arg out)/map"/>
  </include>

  <node pkg="minor" type="autodrive" name="autodrive" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="loops" value="$(arg loops)"/>
    <param name="shutdown_when_done" value="true"/>
  </node>

  <node pkg="minor" type="demo_recorder" name="demo_recorder" output="screen"
        required="$(arg stop_when_done)">
    <param name="world" value="$(arg world)"/>
    <param name="out_dir" value="$(arg out)"/>
    <param name="stop_when_done" value="$(arg stop_when_done)"/>
  </node>

  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-O $(arg bag_file) /scan /tf /tf_static /odom /ground_truth/odom /clock"/>
</launch>
