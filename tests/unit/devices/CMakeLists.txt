# Each device keeps its tests in its own folder.
include(${CMAKE_CURRENT_SOURCE_DIR}/serial/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ptu/tests.cmake)
# Device health as the loop sees it (fault and hold records).
eyecontact_test(test_fault_monitor
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_fault_monitor.cpp
  DEPENDS eyecontact::devices nlohmann_json::nlohmann_json)
