# devices: serial transports, the URG-04LX (SCIP 2.0) and PTU-D46 codecs, drivers and emulators.
# Each device keeps its source list in its own folder.
set(DEVICES_SOURCES "")
include(${CMAKE_CURRENT_SOURCE_DIR}/serial/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ptu/sources.cmake)
# Device health as the loop sees it: fault records and the FSM's hold.
list(APPEND DEVICES_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fault_monitor.cpp)
eyecontact_module(devices SOURCES ${DEVICES_SOURCES} DEPENDS eyecontact::core util)
