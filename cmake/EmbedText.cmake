# Writes a C++ file holding text files as std::string_view constants (run with cmake -P), so that
# nothing is read at run time:
#   cmake -DOUT=file.cpp -DHEADER=eyecontact/x.hpp -DNAMESPACE=eyecontact::x
#         -DNAMES=kA,kB -DFILES=path/a,path/b -DFROM="a and b" -P cmake/EmbedText.cmake
# HEADER declares the constants (extern const std::string_view kA;).
string(REPLACE "," ";" names "${NAMES}")
string(REPLACE "," ";" files "${FILES}")
set(delim "eyecontact_text")
set(body "")
foreach(name file IN ZIP_LISTS names files)
  file(READ ${file} text)
  string(FIND "${text}" ")${delim}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${file} contains the raw-string delimiter )${delim}\"")
  endif()
  string(APPEND body "const std::string_view ${name} = R\"${delim}(${text})${delim}\";\n")
endforeach()
file(WRITE ${OUT} "// Generated from ${FROM}; do not edit.\n"
  "#include \"${HEADER}\"\n"
  "namespace ${NAMESPACE} {\n"
  "${body}"
  "}\n")
