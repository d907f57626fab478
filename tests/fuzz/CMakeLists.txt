# libFuzzer targets, one per parser of outside input. Build with the `fuzz` preset (clang), which
# instruments every library with fuzzer-no-link,address,undefined (coverage and sanitizers reach
# the code under test, not only the harness); tools/fuzz runs each for a bounded time.
function(eyecontact_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE eyecontact_options ${ARG_DEPENDS})
endfunction()
include(${CMAKE_CURRENT_SOURCE_DIR}/scip.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/ptu.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/vision.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/console.cmake OPTIONAL)
