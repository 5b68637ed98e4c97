<!-- Keyboard teleop for the burger (w/x linear, a/d angular, s or space stop). -->
<launch>
  <arg name="terminal" default="xterm -e" doc="launch-prefix that opens a terminal; empty to use this one"/>
  <node pkg="minor" type="teleop_keyboard" name="teleop" output="screen" launch-prefix="$(arg terminal)"/>
</launch>
