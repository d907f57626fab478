# The ROS 2 bridge's functional core (messages, stamps, frames, names), its IDL against the .msg
# definitions, its keys; and the shell (a real Cyclone DDS participant on loopback, its reader
# in the same test) with its hand-offs.
eyecontact_test(test_ros2
  SOURCES test_ros2_messages.cpp test_ros2_idl.cpp test_ros2_config.cpp
  DEPENDS eyecontact::ros2 eyecontact::ros2_dds eyecontact::core)
target_compile_definitions(test_ros2 PRIVATE EYECONTACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
