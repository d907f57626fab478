# BTM: scan conversion, distance image, ellipse particle filter, track manager (issue 4).
eyecontact_test(test_tracking
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_scan_points.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_body_tracker.cpp
  DEPENDS eyecontact::tracking
  TIMEOUT 300)
