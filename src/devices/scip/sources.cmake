# SCIP 2.0 (Hokuyo URG-04LX): sans-IO codec and the deterministic device model.
list(APPEND DEVICES_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/status.cpp
  ${CMAKE_CURRENT_LIST_DIR}/request.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reply_parser.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reply_encoder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/urg_model.cpp)
# The URG-04LX driver (host side, over a serial::Link) and the pty emulator shell around UrgModel.
list(APPEND DEVICES_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/urg_driver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/urg_emulator.cpp)
