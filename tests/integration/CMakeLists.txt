# Integration tests run the real executables (and, for devices, real pseudo-terminals).
eyecontact_test(test_daemon
  SOURCES test_daemon.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS threaded integration
  TIMEOUT 300)
target_compile_definitions(test_daemon PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>")
add_dependencies(test_daemon eyecontactd)

# The systemd unit, checked by systemd's own tools (skipped where systemd-analyze is missing).
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  add_test(NAME systemd_unit_verifies
           COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-unit $<TARGET_FILE:eyecontactd> 2.5)
  set_tests_properties(systemd_unit_verifies PROPERTIES LABELS unit)
endif()
