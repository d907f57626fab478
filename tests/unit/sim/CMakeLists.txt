# sim: the virtual room, participant and sensors (issue 7).
eyecontact_test(test_sim
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_room.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_participant.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_sensors.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_fault_plan.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_params.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_perception.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_rigs.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_head_renderer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_world.cpp
  DEPENDS eyecontact::sim eyecontact::tracking opencv_calib3d
  TIMEOUT 300)

# Its own binary: it replaces the global operator new.
eyecontact_test(test_sim_no_alloc
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_no_alloc.cpp
  DEPENDS eyecontact::sim)
target_compile_options(test_sim_no_alloc PRIVATE -Wno-mismatched-new-delete)
