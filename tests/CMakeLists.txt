find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(unit)
add_subdirectory(integration)
if(EYECONTACT_BENCH)
  add_subdirectory(bench)
endif()
