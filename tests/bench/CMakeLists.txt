find_package(benchmark REQUIRED)
add_executable(eyecontact-bench bench_core.cpp)
target_link_libraries(eyecontact-bench PRIVATE eyecontact::runtime benchmark::benchmark_main)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip.cmake)
