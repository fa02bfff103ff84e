# tactex_msgs as a ROS 2 package: copy this directory into a colcon workspace
# (installed: share/tactex/ros2/tactex_msgs) and `colcon build`.
cmake_minimum_required(VERSION 3.8)
project(tactex_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(unique_identifier_msgs REQUIRED)
find_package(action_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ReconfigurationEvent.msg"
  "action/Explore.action"
  DEPENDENCIES std_msgs unique_identifier_msgs action_msgs)
ament_package()
