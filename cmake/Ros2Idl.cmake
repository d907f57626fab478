# The ROS 2 message types of the DDS bridge (docs/ros2.md): one IDL file each under ros2/idl/,
# written from the public ROS 2 definitions and eyecontact_msgs (ros2/eyecontact_msgs/msg).
# Code is generated from them at build time into the build tree, never committed: by Cyclone
# DDS's idlc (C, the daemon's side) and, for the cross-vendor test, by eProsima's fastddsgen
# (C++, tests/ros2/).
set(EYECONTACT_ROS2_IDL_DIR ${PROJECT_SOURCE_DIR}/ros2/idl)
set(EYECONTACT_ROS2_TYPES
  builtin_interfaces/msg/Time
  std_msgs/msg/Header
  geometry_msgs/msg/Point
  geometry_msgs/msg/Vector3
  geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Pose
  geometry_msgs/msg/PoseStamped
  geometry_msgs/msg/Transform
  geometry_msgs/msg/TransformStamped
  sensor_msgs/msg/LaserScan
  tf2_msgs/msg/TFMessage
  eyecontact_msgs/msg/Action
  eyecontact_msgs/msg/Body
  eyecontact_msgs/msg/Episode
  eyecontact_msgs/msg/HeadPose
  eyecontact_msgs/msg/Override
  eyecontact_msgs/msg/Situation
  eyecontact_msgs/msg/State)
set(_idl_all "")
foreach(t ${EYECONTACT_ROS2_TYPES})
  list(APPEND _idl_all ${EYECONTACT_ROS2_IDL_DIR}/${t}.idl)
endforeach()
set(EYECONTACT_ROS2_IDL_FILES ${_idl_all})

# eyecontact_idl_cyclone(OUT_DIR SOURCES_VAR): C sources and headers from idlc into OUT_DIR
# (the IDL's folders kept: #include "sensor_msgs/msg/LaserScan.h").
function(eyecontact_idl_cyclone out_dir sources_var)
  find_program(EYECONTACT_IDLC idlc REQUIRED)
  set(sources "")
  foreach(t ${EYECONTACT_ROS2_TYPES})
    add_custom_command(
      OUTPUT ${out_dir}/${t}.c ${out_dir}/${t}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND ${EYECONTACT_IDLC} -l c -x final -I ${EYECONTACT_ROS2_IDL_DIR}
              -b ${EYECONTACT_ROS2_IDL_DIR} -o ${out_dir} ${EYECONTACT_ROS2_IDL_DIR}/${t}.idl
      DEPENDS ${EYECONTACT_ROS2_IDL_FILES}
      COMMENT "idlc ${t}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${t}.c)
  endforeach()
  set(${sources_var} ${sources} PARENT_SCOPE)
endfunction()

# eyecontact_idl_fastdds(OUT_DIR SOURCES_VAR): C++ types and their TopicDataTypes from fastddsgen
# into OUT_DIR/<pkg>/msg/. fastddsgen writes every included type beside the one asked for, so
# each file is generated in a folder of its own and only its own four files are copied out (no
# two generator runs write one file).
function(eyecontact_idl_fastdds out_dir sources_var)
  find_program(EYECONTACT_FASTDDSGEN fastddsgen REQUIRED)
  set(sources "")
  foreach(t ${EYECONTACT_ROS2_TYPES})
    get_filename_component(dir ${t} DIRECTORY)
    get_filename_component(name ${t} NAME)
    set(work ${out_dir}/_work/${t})
    set(files ${name}.h ${name}.cxx ${name}PubSubTypes.h ${name}PubSubTypes.cxx)
    set(outputs "")
    set(copies "")
    foreach(f ${files})
      list(APPEND outputs ${out_dir}/${dir}/${f})
      list(APPEND copies ${work}/${f})
    endforeach()
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${work} ${out_dir}/${dir}
      COMMAND ${EYECONTACT_FASTDDSGEN} -replace -t ${work} -I ${EYECONTACT_ROS2_IDL_DIR} -d ${work}
             
              ${EYECONTACT_ROS2_IDL_DIR}/${t}.idl
      COMMAND ${CMAKE_COMMAND} -E copy ${copies} ${out_dir}/${dir}
      DEPENDS ${EYECONTACT_ROS2_IDL_FILES}
      COMMENT "fastddsgen ${t}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${t}.cxx ${out_dir}/${t}PubSubTypes.cxx)
  endforeach()
  set(${sources_var} ${sources} PARENT_SCOPE)
endfunction()
