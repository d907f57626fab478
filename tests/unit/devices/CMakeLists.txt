# Each device keeps its tests in its own folder.
include(${CMAKE_CURRENT_SOURCE_DIR}/serial/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ptu/tests.cmake)
