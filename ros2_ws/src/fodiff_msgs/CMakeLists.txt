cmake_minimum_required(VERSION 3.16)
project(fodiff_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

include(cmake/drop_missing_include_dirs.cmake)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/FieldState.msg"
  "msg/ActuatorState.msg"
  "msg/SprayCommand.msg"
  "msg/RobotCell.msg"
  "msg/CoverageState.msg"
  "msg/RunEvent.msg"
  DEPENDENCIES std_msgs geometry_msgs
)

# After rosidl_generate_interfaces: it imports the dependencies' Python targets.
fodiff_drop_missing_include_dirs()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
