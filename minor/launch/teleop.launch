<!-- Keyboard teleop for the burger (w/x linear, a/d angular, s or space stop). -->
<launch>
  <arg name="terminal" default="xterm -e"
       doc="command that opens a terminal for teleop ('gnome-terminal --', ...); empty, or not installed: the terminal roslaunch runs in"/>
  <node pkg="minor" type="teleop_keyboard" name="teleop" output="screen"
        launch-prefix="rosrun minor in_terminal '$(arg terminal)'"/>
</launch>
