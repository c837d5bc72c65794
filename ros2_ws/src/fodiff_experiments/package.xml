<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fodiff_experiments</name>
  <version>0.1.0</version>
  <description>Experiments at scale on the fodiff core (no ROS): parameter sweeps run on Dask, their results and figures, gain tuning, robustness, and the reproduction of the paper's results.</description>
  <maintainer email="dev@fodiff.invalid">fodiff developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>fodiff_core</exec_depend>
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
