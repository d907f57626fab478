find_package(benchmark REQUIRED)
add_executable(eyecontact-bench bench_core.cpp)
target_link_libraries(eyecontact-bench PRIVATE eyecontact::runtime benchmark::benchmark_main)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip.cmake)
add_executable(bench_tracking bench_tracking.cpp)
target_link_libraries(bench_tracking PRIVATE eyecontact_options eyecontact::tracking benchmark::benchmark_main)
target_include_directories(bench_tracking PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(bench_tracking PRIVATE -Wno-mismatched-new-delete)  # counting_new.hpp
add_executable(bench_output bench_output.cpp)
target_link_libraries(bench_output PRIVATE eyecontact_options eyecontact::output benchmark::benchmark_main)
include(${CMAKE_CURRENT_SOURCE_DIR}/vision.cmake)
# The BTM's accuracy table (a measuring tool, not a benchmark library user): docs/tracking.md.
add_executable(btm_accuracy btm_accuracy.cpp)
target_link_libraries(btm_accuracy PRIVATE eyecontact_options eyecontact::tracking eyecontact::devices
  eyecontact::sim)
target_include_directories(btm_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests)
