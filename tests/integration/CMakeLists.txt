# Integration tests run the real executables (and, for devices, real pseudo-terminals).
eyecontact_test(test_daemon
  SOURCES test_daemon.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS threaded integration
  TIMEOUT 300)
target_compile_definitions(test_daemon PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>")
add_dependencies(test_daemon eyecontactd)
