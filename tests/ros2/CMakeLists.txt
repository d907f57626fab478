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
# A test peer, compiled for build time (CI builds it in three trees): the generated sources in a
# few unity batches, no optimisation, no debug info.
set_target_properties(fastdds_peer PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
target_compile_options(fastdds_peer PRIVATE -O0 -g0)
