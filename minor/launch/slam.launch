<!-- The whole system: simulator + PF-TinySLAM + rviz, optionally teleop, autodrive
     and a bag recording. `roslaunch minor slam.launch` -->
<launch>
  <arg name="world" default="turtlebot3_world" doc="simulated world (see sim.launch)"/>
  <arg name="rviz" default="true" doc="start rviz with minor/rviz/slam.rviz"/>
  <arg name="teleop" default="false" doc="start the keyboard teleop (in `terminal`)"/>
  <arg name="terminal" default="xterm -e" doc="command that opens a terminal for teleop; empty, or not installed: this terminal"/>
  <arg name="autodrive" default="false" doc="drive the world's route automatically"/>
  <arg name="loops" default="1" doc="autodrive: laps of the route"/>
  <arg name="use_odom" default="unset" doc="true/false: use odometry; unset: the params file's (true)"/>
  <arg name="particles" default="unset" doc="number of particles; unset: the params file's (10)"/>
  <arg name="params" default="$(find minor)/config/slam.yaml" doc="YAML file of node parameters"/>
  <arg name="record" default="false" doc="record the simulator's scan, tf, odom, ground truth and clock to a bag (not minor's outputs)"/>
  <arg name="bag_file" default="$(env HOME)/minor_run.bag" doc="where record writes"/>
  <arg name="use_sim_time" default="false" doc="run the simulator on simulated time"/>
  <arg name="speed" default="1.0" doc="simulated seconds per wall second (with use_sim_time)"/>
  <arg name="seed" default="-1" doc="simulator noise seed (-1: random)"/>
  <arg name="state" default="unset" doc="saved state to resume mapping from (~save_state, slam_offline --save-state); unset: a new map"/>
  <arg name="resume_pose" default="unset" doc="with state: X,Y,YAW (m, m, rad) where the robot stands in the loaded map; unset: the saved pose if the first scan fits there, else found by a global search"/>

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
    <arg name="state" value="$(arg state)"/>
    <arg name="resume_pose" value="$(arg resume_pose)"/>
  </include>

  <node if="$(arg autodrive)" pkg="minor" type="autodrive" name="autodrive" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="loops" value="$(arg loops)"/>
  </node>

  <include if="$(arg teleop)" file="$(find minor)/launch/teleop.launch">
    <arg name="terminal" value="$(arg terminal)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find minor)/rviz/slam.rviz"/>

  <!-- The simulator's topics only: minor's map, particles, pose, trajectory and
       diagnostics stay out. Its map -> odom shares /tf with the odometry and goes in;
       bag.launch (tf_relay) drops it on replay, slam_offline never reads it. -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-O $(arg bag_file) /scan /tf /tf_static /odom /ground_truth/odom /clock"/>
</launch>
