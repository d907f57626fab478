eyecontact_test(test_ptu
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_encode.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_reply_parser.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_device_codec.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_motion.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_model.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_conversions.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_reach.cpp
  DEPENDS eyecontact::devices)

# PtuDriver against PtuEmulator over real pseudo-terminals (threads, real time).
eyecontact_test(test_ptu_driver
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_ptu_driver.cpp
  DEPENDS eyecontact::devices
  LABELS threaded
  TIMEOUT 300
  REALTIME_CASES "PtuDriver.HeadTurn*:PtuDriver.HeadShake*:PtuDriver.FeedbackIsAtLeast10Hz*:PtuDriver.MotionMeter*")

# `eyecontact emulate ptu` + `eyecontact probe ptu` as child processes.
eyecontact_test(test_ptu_cli
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_ptu_cli.cpp
  DEPENDS eyecontact::core nlohmann_json::nlohmann_json
  LABELS threaded
  TIMEOUT 300)
target_compile_definitions(test_ptu_cli PRIVATE EYECONTACT_PATH="$<TARGET_FILE:eyecontact>")
add_dependencies(test_ptu_cli eyecontact)
