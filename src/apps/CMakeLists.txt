# eyecontactd picks its rig in launch.cpp: the robot's, or the simulated lab's (EYECONTACT_SIM).
add_executable(eyecontactd eyecontactd.cpp launch.cpp)
target_link_libraries(eyecontactd PRIVATE eyecontact::runtime CLI11::CLI11)
if(EYECONTACT_SIM)
  target_link_libraries(eyecontactd PRIVATE eyecontact::sim)
  target_compile_definitions(eyecontactd PRIVATE EYECONTACT_SIM=1)
else()
  target_compile_definitions(eyecontactd PRIVATE EYECONTACT_SIM=0)
  set_target_properties(eyecontactd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  return()  # the robot-only build: eyecontactd and nothing else
endif()

# The operator tool: every file in commands/ adds its own subcommands (see commands/registry.hpp).
file(GLOB EYECONTACT_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(eyecontact eyecontact.cpp launch.cpp ${EYECONTACT_COMMANDS})
target_link_libraries(eyecontact PRIVATE eyecontact::runtime eyecontact::sim eyecontact::tracking eyecontact::vision CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(eyecontact PRIVATE EYECONTACT_SIM=1)
# `eyecontact eyes` and `eyecontact say` (commands/eyes.cpp, commands/say.cpp).
target_link_libraries(eyecontact PRIVATE eyecontact::output)
# Its image and video commands (head, head-truth, eyes), like eyecontactd, reach OpenCV's videoio
# and imgcodecs only through the media plugin (include/eyecontact/media/media.hpp).

set_target_properties(eyecontactd eyecontact PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
