# libFuzzer targets, one per parser of outside input. Build with the `fuzz` preset (clang);
# .ci/run runs each for a bounded time. Each device keeps its targets in its own folder.
function(eyecontact_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS})
endfunction()
include(${CMAKE_CURRENT_SOURCE_DIR}/scip.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/ptu.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake OPTIONAL)
