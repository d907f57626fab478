# Writes a C++ file holding the operator console's page (run with cmake -P): no file is read at
# run time and nothing is fetched from elsewhere.
file(READ ${PAGE} page_text)
set(delim "eyecontact_page")
string(FIND "${page_text}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "the page contains the raw-string delimiter )${delim}\"")
endif()
file(WRITE ${OUT} "// Generated from src/console/page/index.html; do not edit.\n"
  "#include \"eyecontact/console/server.hpp\"\n"
  "namespace eyecontact::console {\n"
  "namespace { constexpr std::string_view kPage = R\"${delim}(${page_text})${delim}\"; }\n"
  "std::string_view console_page() { return kPage; }\n"
  "}\n")
