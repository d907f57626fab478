# Each device keeps its tests in its own folder.
if(NOT EYECONTACT_TMP_NO_DEVICES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/scip/tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/ptu/tests.cmake OPTIONAL)
endif()
