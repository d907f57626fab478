# HDTM per-frame cost at 640×480 (issue 5): tracking (ROI) vs searching (whole frame + tiles).
find_package(benchmark REQUIRED)
add_executable(bench_vision ${CMAKE_CURRENT_LIST_DIR}/bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE eyecontact_options eyecontact::vision
  opencv_imgcodecs benchmark::benchmark_main)
