<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fodiff_field</name>
  <version>0.1.0</version>
  <description>Field node of fodiff: integrates the tempered anomalous diffusion PDE and owns simulated time.</description>
  <maintainer email="dev@fodiff.invalid">fodiff developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>fodiff_core</exec_depend>
  <exec_depend>fodiff_msgs</exec_depend>
  <exec_depend>fodiff_ros</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
