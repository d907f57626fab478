# The ROS 2 bridge against the other DDS vendor (docs/ros2.md, "What was verified"): a Fast DDS
# program whose types fastddsgen generates, at build time into this build folder, from the same
# IDL as the daemon's (ros2/idl/).
include(${PROJECT_SOURCE_DIR}/cmake/Ros2Idl.cmake)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
eyecontact_idl_fastdds(${CMAKE_CURRENT_BINARY_DIR}/idl _fastdds_types)
add_executable(fastdds_peer fastdds_peer.cpp ${_fastdds_types})
# Generated code and a test peer: the project's warning flags are for its own code.
target_include_directories(fastdds_peer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/idl)
target_link_libraries(fastdds_peer PRIVATE fastrtps fastcdr nlohmann_json::nlohmann_json
                      Threads::Threads)
set_target_properties(fastdds_peer PROPERTIES UNITY_BUILD OFF)
