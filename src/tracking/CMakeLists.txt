# tracking (BTM, paper §4.2): scan → room points, distance image, ellipse particle filter, track
# manager. OpenCV only for cv::distanceTransform; its imported targets keep its headers SYSTEM.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
eyecontact_module(tracking
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/scan_points.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/distance_image.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/body_filter.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ellipse_body_tracker.cpp
  DEPENDS eyecontact::core ${OpenCV_LIBS})
