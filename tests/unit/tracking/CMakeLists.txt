# BTM: scan conversion, distance image, ellipse particle filter, track manager (issue 4).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
eyecontact_test(test_tracking
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_scan_points.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_body_tracker.cpp
  DEPENDS eyecontact::tracking ${OpenCV_LIBS}
  TIMEOUT 300)

# The same tracker on scans from the URG emulator (RoomScene noise, SCIP codec): the
# per-scenario RMS errors of docs/performance.md.
eyecontact_test(test_btm_scenarios
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_btm_scenarios.cpp
  DEPENDS eyecontact::tracking eyecontact::devices
  TIMEOUT 300)

eyecontact_test(test_tracking_no_alloc
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_no_alloc.cpp
  DEPENDS eyecontact::tracking)
target_compile_options(test_tracking_no_alloc PRIVATE -Wno-mismatched-new-delete)
