<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fodiff_core</name>
  <version>0.1.0</version>
  <description>Numerics and control of fodiff (numpy/scipy, no ROS): fractional operators, the tempered anomalous diffusion solver, CVT coverage, FOPI controllers, scenarios and the headless driver.</description>
  <maintainer email="dev@fodiff.invalid">fodiff developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
