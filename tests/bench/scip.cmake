# SCIP 2.0 codec micro-benchmarks (decode of a full URG-04LX MD block).
find_package(benchmark REQUIRED)
add_executable(bench_scip ${CMAKE_CURRENT_LIST_DIR}/bench_scip.cpp)
target_link_libraries(bench_scip PRIVATE eyecontact_options eyecontact::devices
  benchmark::benchmark_main)
