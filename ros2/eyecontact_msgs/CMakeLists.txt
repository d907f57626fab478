# A ROS 2 package (ament): copy or link this folder into a workspace's src/ and `colcon build`.
# Not part of eyecontact's own build; the daemon uses the IDL in ../idl/eyecontact_msgs, which
# tests/unit/ros2 checks against these .msg files field by field.
cmake_minimum_required(VERSION 3.8)
project(eyecontact_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Action.msg"
  "msg/Body.msg"
  "msg/Episode.msg"
  "msg/HeadPose.msg"
  "msg/Override.msg"
  "msg/Situation.msg"
  "msg/State.msg"
  DEPENDENCIES std_msgs geometry_msgs)
ament_package()
