eyecontact_test(test_scip
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_encoding.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_request.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_reply_parser.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_urg_model.cpp
  DEPENDS eyecontact::devices)
# UrgDriver against UrgEmulator over real ptys, and the emulate/probe commands as processes.
eyecontact_test(test_urg_driver
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_urg_driver.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_urg_cli.cpp
  DEPENDS eyecontact::devices nlohmann_json::nlohmann_json
  LABELS threaded
  TIMEOUT 300)
target_compile_definitions(test_urg_driver PRIVATE EYECONTACT_PATH="$<TARGET_FILE:eyecontact>")
add_dependencies(test_urg_driver eyecontact)
