# devices: serial transports, the URG-04LX (SCIP 2.0) and PTU-D46 codecs, drivers and emulators.
# Each device keeps its source list in its own folder.
set(DEVICES_SOURCES "")
if(NOT EYECONTACT_TMP_NO_DEVICES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/scip/sources.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/ptu/sources.cmake OPTIONAL)
endif()
eyecontact_module(devices SOURCES ${DEVICES_SOURCES} DEPENDS eyecontact::core)
