find_package(benchmark REQUIRED)
add_executable(eyecontact-bench bench_core.cpp)
target_link_libraries(eyecontact-bench PRIVATE eyecontact::runtime benchmark::benchmark_main)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip.cmake)
add_executable(bench_tracking bench_tracking.cpp)
target_link_libraries(bench_tracking PRIVATE eyecontact_options eyecontact::tracking benchmark::benchmark_main)
target_include_directories(bench_tracking PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(bench_tracking PRIVATE -Wno-mismatched-new-delete)  # counting_new.hpp
