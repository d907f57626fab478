# ros2: the ROS 2 DDS bridge (docs/ros2.md). messages.cpp is the functional core (eyecontact's
# data as ROS 2 messages, stamps, frames: no DDS); bridge.cpp is the thin shell of one thread and
# a Cyclone DDS participant, whose C types idlc generates from ros2/idl/ at build time.
include(${PROJECT_SOURCE_DIR}/cmake/Ros2Idl.cmake)
find_package(CycloneDDS REQUIRED)
enable_language(C)

eyecontact_module(ros2
  SOURCES messages.cpp
  DEPENDS eyecontact::core eyecontact::behaviour nlohmann_json::nlohmann_json)

# The generated C types: their own object library, without the project's C++ warning flags.
eyecontact_idl_cyclone(${CMAKE_CURRENT_BINARY_DIR}/idl _cyclone_types)
add_library(eyecontact_ros2_types OBJECT ${_cyclone_types})
set_target_properties(eyecontact_ros2_types PROPERTIES POSITION_INDEPENDENT_CODE ON
                      UNITY_BUILD OFF)
target_include_directories(eyecontact_ros2_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/idl)
target_link_libraries(eyecontact_ros2_types PUBLIC CycloneDDS::ddsc)

add_library(eyecontact_ros2_dds STATIC bridge.cpp $<TARGET_OBJECTS:eyecontact_ros2_types>)
target_include_directories(eyecontact_ros2_dds PUBLIC ${PROJECT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_BINARY_DIR}/idl)
target_link_libraries(eyecontact_ros2_dds PUBLIC eyecontact_options eyecontact::ros2
                      eyecontact::core CycloneDDS::ddsc Threads::Threads fmt::fmt)
add_library(eyecontact::ros2_dds ALIAS eyecontact_ros2_dds)
