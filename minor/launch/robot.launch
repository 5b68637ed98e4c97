<!-- minor on a real robot: the laser's driver (when installed), the laser's mount as a
     static base -> laser transform, and PF-TinySLAM with the laser's profile
     (config/LIDAR.yaml). The robot's odometry (odom -> base tf) comes from its own
     bringup. `roslaunch minor robot.launch lidar:=lds02`, then run check_robot
     for the same lidar (docs/on_your_robot.md). -->
<launch>
  <arg name="lidar" default="lds01"
       doc="laser profile: lds01, lds02, rplidar_a1, rplidar_s1, urg04lx, utm30lx, long_range"/>
  <arg name="params" default="$(find minor)/config/$(arg lidar).yaml" doc="YAML file of node parameters (the lidar's profile)"/>
  <arg name="driver" default="true" doc="start the laser's driver (when its package is installed)"/>
  <arg name="port" default="unset" doc="the laser's serial port; unset: /dev/ttyUSB0 (LDS, RPLIDAR) or /dev/ttyACM0 (Hokuyo)"/>
  <arg name="scan_topic" default="scan" doc="LaserScan topic the driver publishes and the slam node reads"/>
  <arg name="laser_frame" default="base_scan" doc="the laser's frame (the driver's frame_id)"/>
  <arg name="base_frame" default="base_footprint" doc="robot base frame (REP 105)"/>
  <arg name="odom_frame" default="odom" doc="odometry frame (REP 105)"/>
  <arg name="use_odom" default="unset" doc="true/false: use odometry from tf; unset: the params file's (true)"/>
  <arg name="publish_laser_tf" default="true" doc="publish base -> laser from laser_x..laser_roll (false: your URDF does)"/>
  <arg name="laser_x" default="-0.032" doc="laser position on the base, forward (m); default: a TurtleBot3 burger"/>
  <arg name="laser_y" default="0.0" doc="laser position on the base, left (m)"/>
  <arg name="laser_z" default="0.182" doc="laser height above the base frame (m)"/>
  <arg name="laser_yaw" default="0.0" doc="laser heading on the base (rad, counter-clockwise)"/>
  <arg name="laser_roll" default="0.0" doc="laser roll (rad): 3.14159 for a laser mounted upside down"/>
  <arg name="rviz" default="false" doc="start rviz with minor/rviz/slam.rviz"/>

  <arg name="serial" value="$(eval (arg('port') if arg('port') not in ('', 'unset') else ('/dev/ttyACM0' if arg('lidar') in ('urg04lx', 'utm30lx') else '/dev/ttyUSB0')))"/>

  <group if="$(arg driver)">
    <node if="$(eval lidar == 'lds01')" pkg="minor" type="run_driver" name="lidar_driver"
          output="screen" args="hls_lfcd_lds_driver hlds_laser_publisher">
      <param name="port" value="$(arg serial)"/>
      <param name="frame_id" value="$(arg laser_frame)"/>
      <remap from="scan" to="$(arg scan_topic)"/>
    </node>
    <node if="$(eval lidar == 'lds02')" pkg="minor" type="run_driver" name="lidar_driver"
          output="screen" args="ld08_driver ld08_driver LD08">
      <param name="frame_id" value="$(arg laser_frame)"/>
      <remap from="scan" to="$(arg scan_topic)"/>
    </node>
    <node if="$(eval lidar in ('rplidar_a1', 'rplidar_s1'))" pkg="minor" type="run_driver"
          name="lidar_driver" output="screen" args="rplidar_ros rplidarNode">
      <param name="serial_port" value="$(arg serial)"/>
      <param name="serial_baudrate" value="$(eval 256000 if lidar == 'rplidar_s1' else 115200)"/>
      <param name="frame_id" value="$(arg laser_frame)"/>
      <param name="angle_compensate" value="true"/>
      <remap from="scan" to="$(arg scan_topic)"/>
    </node>
    <node if="$(eval lidar in ('urg04lx', 'utm30lx'))" pkg="minor" type="run_driver"
          name="lidar_driver" output="screen" args="urg_node urg_node">
      <param name="serial_port" value="$(arg serial)"/>
      <param name="frame_id" value="$(arg laser_frame)"/>
      <remap from="scan" to="$(arg scan_topic)"/>
    </node>
    <node if="$(eval lidar == 'long_range')" pkg="minor" type="run_driver" name="lidar_driver"
          output="screen" args="- sick_scan"/>
  </group>

  <node if="$(arg publish_laser_tf)" pkg="minor" type="static_transform" name="base_to_laser"
        args="$(arg laser_x) $(arg laser_y) $(arg laser_z) $(arg laser_yaw) 0 $(arg laser_roll) $(arg base_frame) $(arg laser_frame)"/>

  <include file="$(find minor)/launch/slam_only.launch">
    <arg name="params" value="$(arg params)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="odom_frame" value="$(arg odom_frame)"/>
    <arg name="use_odom" value="$(arg use_odom)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find minor)/rviz/slam.rviz"/>
</launch>
