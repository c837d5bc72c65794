<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fodiff_bringup</name>
  <version>0.1.0</version>
  <description>System-level fodiff: scenario files, recorder, replay, report and process launcher.</description>
  <maintainer email="dev@fodiff.invalid">fodiff developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>fodiff_core</exec_depend>
  <exec_depend>fodiff_msgs</exec_depend>
  <exec_depend>fodiff_ros</exec_depend>
  <exec_depend>fodiff_field</exec_depend>
  <exec_depend>fodiff_coordinator</exec_depend>
  <exec_depend>fodiff_actuator</exec_depend>
  <exec_depend>rclpy</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
