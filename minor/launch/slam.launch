<!-- The whole system: simulator + PF-TinySLAM + rviz, optionally teleop, autodrive
     and a bag recording. `roslaunch minor slam.launch` -->
<launch>
  <arg name="world" default="turtlebot3_world" doc="simulated world (see sim.launch)"/>
  <arg name="rviz" default="true" doc="start rviz with minor/rviz/slam.rviz"/>
  <arg name="teleop" default="false" doc="open the keyboard teleop in its own terminal"/>
  <arg name="autodrive" default="false" doc="drive the world's route automatically"/>
  <arg name="loops" default="1" doc="autodrive: laps of the route"/>
  <arg name="use_odom" default="true" doc="use odometry; false maps on scans alone"/>
  <arg name="particles" default="10" doc="number of particles"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="record" default="false" doc="record scan, tf, odom, ground truth and clock to a bag"/>
  <arg name="bag_file" default="$(env HOME)/minor_run.bag" doc="where record writes"/>
  <arg name="use_sim_time" default="false" doc="run the simulator on simulated time"/>
  <arg name="speed" default="1.0" doc="simulated seconds per wall second (with use_sim_time)"/>
  <arg name="seed" default="-1" doc="simulator noise seed (-1: random)"/>

  <include file="$(find minor)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>

  <include file="$(find minor)/launch/slam_only.launch">
    <arg name="use_odom" value="$(arg use_odom)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="params" value="$(arg params)"/>
  </include>

  <node if="$(arg autodrive)" pkg="minor" type="autodrive" name="autodrive" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="loops" value="$(arg loops)"/>
  </node>

  <include if="$(arg teleop)" file="$(find minor)/launch/teleop.launch"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find minor)/rviz/slam.rviz"/>

  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-O $(arg bag_file) /scan /tf /tf_static /odom /ground_truth/odom /clock"/>
</launch>
