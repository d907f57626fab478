# PTU-D46: sans-IO codec (both sides of the wire), motion profile, device model, conversions.
list(APPEND DEVICES_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/protocol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/host_codec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/device_codec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reach.cpp
  ${CMAKE_CURRENT_LIST_DIR}/conversions.cpp)
# PTU-D46 driver (host side over a serial::Link) and the pty emulator shell around PtuModel.
list(APPEND DEVICES_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/driver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/emulator.cpp)
