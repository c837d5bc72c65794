<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fodiff_ros</name>
  <version>0.1.0</version>
  <description>ROS glue shared by the fodiff nodes: parameter declaration from the scenario schema, QoS, message conversion, node main loop.</description>
  <maintainer email="dev@fodiff.invalid">fodiff developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>fodiff_core</exec_depend>
  <exec_depend>fodiff_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
