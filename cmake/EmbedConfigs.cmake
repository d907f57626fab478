# Writes a C++ file holding the text of the embedded config files (run with cmake -P).
file(READ ${SIM} sim_text)
file(READ ${ROBOT} robot_text)
set(delim "eyecontact_cfg")
string(FIND "${sim_text}${robot_text}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "a config file contains the raw-string delimiter )${delim}\"")
endif()
file(WRITE ${OUT} "// Generated from config/sim.yaml and config/eyecontact.yaml; do not edit.\n"
  "#include \"eyecontact/core/embedded_configs.hpp\"\n"
  "namespace eyecontact::embedded {\n"
  "const std::string_view kSimYaml = R\"${delim}(${sim_text})${delim}\";\n"
  "const std::string_view kRobotYaml = R\"${delim}(${robot_text})${delim}\";\n"
  "}\n")
