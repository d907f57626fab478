add_executable(eyecontactd eyecontactd.cpp)
target_link_libraries(eyecontactd PRIVATE eyecontact::runtime CLI11::CLI11)

# The operator tool: every file in commands/ adds its own subcommands (see commands/registry.hpp).
file(GLOB EYECONTACT_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(eyecontact eyecontact.cpp ${EYECONTACT_COMMANDS})
target_link_libraries(eyecontact PRIVATE eyecontact::runtime eyecontact::tracking eyecontact::vision CLI11::CLI11 nlohmann_json::nlohmann_json)
# `eyecontact eyes` and `eyecontact say` (commands/eyes.cpp, commands/say.cpp).
target_link_libraries(eyecontact PRIVATE eyecontact::output)

set_target_properties(eyecontactd eyecontact PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
