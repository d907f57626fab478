# CPack pre-build script (CPACK_PRE_BUILD_SCRIPTS, cmake/Packaging.cmake): gzips the manual pages
# of the staging tree as Debian policy asks (gzip -9n: best compression, no name or time stamp,
# so the same page gives the same bytes). CPACK_TEMPORARY_INSTALL_DIRECTORY is the staging tree.
find_program(EYECONTACT_GZIP gzip REQUIRED)
file(GLOB_RECURSE _ec_pages LIST_DIRECTORIES false "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*")
list(FILTER _ec_pages INCLUDE REGEX "/share/man/man[1-9]/[^/]+\\.[1-9]$")
if(NOT _ec_pages)
  message(FATAL_ERROR "CompressManPages: no manual page under ${CPACK_TEMPORARY_INSTALL_DIRECTORY}")
endif()
foreach(_ec_page IN LISTS _ec_pages)
  execute_process(COMMAND ${EYECONTACT_GZIP} -9nf "${_ec_page}" RESULT_VARIABLE _ec_rc)
  if(NOT _ec_rc EQUAL 0)
    message(FATAL_ERROR "CompressManPages: gzip ${_ec_page} failed (${_ec_rc})")
  endif()
endforeach()
