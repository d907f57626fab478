# tracking (BTM, paper §4.2): scan → room points, distance image, ellipse particle filter, track
# manager. Eigen only: the distance transform is our own (OpenCV's allocates per call); the tests
# check it against cv::distanceTransform.
eyecontact_module(tracking
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/scan_points.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/distance_image.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/body_filter.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ellipse_body_tracker.cpp
  DEPENDS eyecontact::core)
