# tracking (BTM, paper §4.2): scan → room points, the beam model, ellipse particle filter, track
# manager. Eigen only.
eyecontact_module(tracking
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/scan_points.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/beam_model.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/body_filter.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ellipse_body_tracker.cpp
  DEPENDS eyecontact::core)
# The beam model's ray loop is written for the vectoriser: blocks of 8 rays, no branches. Its one
# square root per ray vectorises only when it need not set errno (nothing here reads errno), and
# GCC's -O2 "very cheap" cost model refuses loops that need a runtime alias or trip-count check.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" OR CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(eyecontact_tracking PRIVATE -fno-math-errno)
endif()
