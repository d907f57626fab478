add_executable(eyecontactd eyecontactd.cpp)
target_link_libraries(eyecontactd PRIVATE eyecontact::runtime CLI11::CLI11)
set_target_properties(eyecontactd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
