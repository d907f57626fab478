# eyecontact_module(NAME SOURCES... DEPENDS targets...)
# Declares the module library `eyecontact_<NAME>` (alias eyecontact::<NAME>); its public headers
# live in include/eyecontact/<NAME>/ and its sources in src/<NAME>/. A module that has only
# headers so far (an interface the later modules implement) is an INTERFACE library.
function(eyecontact_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  if(ARG_SOURCES)
    add_library(eyecontact_${name} STATIC ${ARG_SOURCES})
    target_include_directories(eyecontact_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(eyecontact_${name} PUBLIC eyecontact_options ${ARG_DEPENDS})
  else()
    add_library(eyecontact_${name} INTERFACE)
    target_include_directories(eyecontact_${name} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(eyecontact_${name} INTERFACE eyecontact_options ${ARG_DEPENDS})
  endif()
  add_library(eyecontact::${name} ALIAS eyecontact_${name})
endfunction()

# eyecontact_test(NAME SOURCES... DEPENDS targets... [LABELS labels...] [TIMEOUT s] [COST c]
#                 [REALTIME_CASES gtest-filter])
# A GoogleTest binary registered with CTest (each TEST a CTest case). Label `threaded` puts it in
# the ThreadSanitizer run of .ci/run. COST (CTest's scheduling weight, default 0) starts the
# binary's cases first under `ctest -j` on a machine without earlier timings: give it to binaries
# whose cases run whole sessions in real time, so the longest ones do not start last.
# REALTIME_CASES (a --gtest_filter pattern, `*` for all) names the cases that hold the wall clock
# to tight bounds (a real-time session's ticks and fault recovery, a PTU move's duration): they
# share the CTest resource lock `realtime`, so no two of them run at once; everything else runs
# beside them.
function(eyecontact_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST;REALTIME_CASES" "SOURCES;DEPENDS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE eyecontact_options ${ARG_DEPENDS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  # One label per test binary (gtest_discover_tests flattens lists): the first one given, else
  # `unit`.
  set(label unit)
  if(ARG_LABELS)
    list(GET ARG_LABELS 0 label)
  endif()
  # The ThreadSanitizer run builds only what its tests need: the target `threaded_tests`
  # (declared in tests/CMakeLists.txt) depends on every binary labelled `threaded`.
  if(label STREQUAL "threaded")
    set_property(GLOBAL APPEND PROPERTY EYECONTACT_THREADED_TESTS ${name})
  endif()
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  if(NOT ARG_REALTIME_CASES STREQUAL "*")
    set(filter "")
    if(ARG_REALTIME_CASES)
      set(filter TEST_FILTER "-${ARG_REALTIME_CASES}")
    endif()
    gtest_discover_tests(${name} ${filter}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      PROPERTIES LABELS ${label} TIMEOUT ${ARG_TIMEOUT} COST ${ARG_COST}
      DISCOVERY_TIMEOUT 60)
  endif()
  if(ARG_REALTIME_CASES)
    gtest_discover_tests(${name} TEST_FILTER "${ARG_REALTIME_CASES}"
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      PROPERTIES LABELS ${label} TIMEOUT ${ARG_TIMEOUT} COST ${ARG_COST} RESOURCE_LOCK realtime
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
