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
  # …and the checker itself can fail: a typo and a unit without hardening are rejected.
  add_test(NAME systemd_unit_check_rejects_typo
           COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-unit $<TARGET_FILE:eyecontactd> 2.5
                   ${PROJECT_SOURCE_DIR}/tests/data/typo.service)
  add_test(NAME systemd_unit_check_rejects_unhardened
           COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-unit $<TARGET_FILE:eyecontactd> 2.5
                   ${PROJECT_SOURCE_DIR}/tests/data/unhardened.service)
  set_tests_properties(systemd_unit_check_rejects_typo PROPERTIES
                       PASS_REGULAR_EXPRESSION "Unknown key 'Restrat'.*printed warnings")
  set_tests_properties(systemd_unit_check_rejects_unhardened PROPERTIES
                       PASS_REGULAR_EXPRESSION "exposure [0-9.]+ is above 2.5")
  set_tests_properties(systemd_unit_verifies systemd_unit_check_rejects_typo
                       systemd_unit_check_rejects_unhardened PROPERTIES LABELS unit)
endif()

# `eyecontact track` over raw URG-04LX captures made by the sensor model.
eyecontact_test(test_track SOURCES test_track.cpp DEPENDS eyecontact::devices eyecontact::tracking nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_track PRIVATE EYECONTACT_PATH="$<TARGET_FILE:eyecontact>")
add_dependencies(test_track eyecontact)
