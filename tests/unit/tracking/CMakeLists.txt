# BTM: scan conversion, the beam model, ellipse particle filter, track manager.
eyecontact_test(test_tracking
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_scan_points.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_beam_model.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_body_tracker.cpp
  DEPENDS eyecontact::tracking
  TIMEOUT 300)

# The same tracker on scans from the URG emulator (RoomScene noise, SCIP codec): the
# per-scenario RMS errors of docs/performance.md.
eyecontact_test(test_btm_scenarios
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_btm_scenarios.cpp
  DEPENDS eyecontact::tracking eyecontact::devices eyecontact::sim
  TIMEOUT 300)

eyecontact_test(test_tracking_no_alloc
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_no_alloc.cpp
  DEPENDS eyecontact::tracking)
target_compile_options(test_tracking_no_alloc PRIVATE -Wno-mismatched-new-delete)
