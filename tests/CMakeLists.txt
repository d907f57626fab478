find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(ros2)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(install)

# Every test binary labelled `threaded` (and, through their dependencies, the executables they
# run): what `tools/test tsan` builds instead of the whole tree.
get_property(_threaded_tests GLOBAL PROPERTY EYECONTACT_THREADED_TESTS)
add_custom_target(threaded_tests)
add_dependencies(threaded_tests ${_threaded_tests})
if(EYECONTACT_BENCH)
  add_subdirectory(bench)
endif()

# Checks over the source tree itself.
add_test(NAME source.loggers_used
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/source/check-loggers.cmake)
set_tests_properties(source.loggers_used PROPERTIES LABELS "source" TIMEOUT 60)

# The review tool (issue 8: tools/eyecontact-review and its package tools/eyecontact_review):
# Python unittest on hand-made session folders, run by Debian's interpreter (python3-pandas &
# co.; another python3 may come first on PATH). The test puts tools/ on sys.path itself.
add_test(NAME review.unit
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/review -v)
set_tests_properties(review.unit PROPERTIES LABELS "review" TIMEOUT 300 COST 500
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
