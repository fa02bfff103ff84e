<?xml version="1.0"?>
<package format="3">
  <name>tactex_msgs</name>
  <version>0.1.0</version>
  <description>Interfaces of the tactex exploration service's ROS 2 face: the Explore action and reconfiguration events.</description>
  <maintainer email="tactex@localhost">tactex</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>unique_identifier_msgs</depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
