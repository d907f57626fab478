# Runs at install time (install(SCRIPT) in CMakeLists.txt): installs the files of /etc/eyecontact.
#
# GNUInstallDirs decides CMAKE_INSTALL_SYSCONFDIR when the build is configured ("etc" under
# /usr/local, "/etc" under /usr), so `cmake --install --prefix …` could not move it. Its rule is
# applied here, with the prefix of this install instead:
#   prefix / or /usr -> /etc/eyecontact        (cmake --install --prefix /usr, the DEB)
#   prefix /opt/X    -> /etc/opt/X/eyecontact
#   any other prefix -> <prefix>/etc/eyecontact  (cmake --install --prefix /tmp/x stays in /tmp/x)
# An explicit other -DCMAKE_INSTALL_SYSCONFDIR is kept as given.
#
# A file that is already there with other content (a lab's edited config) is not overwritten:
# the new default goes beside it as <name>.new, and a message says so. (The DEB marks both files
# as conffiles; dpkg asks instead.)
#
# Set by CMakeLists.txt before this script: EYECONTACT_INSTALL_SYSCONFDIR, EYECONTACT_ETC_FILES.

set(_ec_sysconf "${EYECONTACT_INSTALL_SYSCONFDIR}")
if(_ec_sysconf STREQUAL "etc" OR _ec_sysconf STREQUAL "/etc")
  if(CMAKE_INSTALL_PREFIX STREQUAL "/" OR CMAKE_INSTALL_PREFIX STREQUAL "/usr"
     OR CMAKE_INSTALL_PREFIX STREQUAL "/usr/")
    set(_ec_etc "/etc")
  elseif(CMAKE_INSTALL_PREFIX MATCHES "^/opt/")
    set(_ec_etc "/etc${CMAKE_INSTALL_PREFIX}")
  else()
    set(_ec_etc "${CMAKE_INSTALL_PREFIX}/etc")
  endif()
elseif(IS_ABSOLUTE "${_ec_sysconf}")
  set(_ec_etc "${_ec_sysconf}")
else()
  set(_ec_etc "${CMAKE_INSTALL_PREFIX}/${_ec_sysconf}")
endif()
set(_ec_dir "${_ec_etc}/eyecontact")

foreach(_ec_file IN LISTS EYECONTACT_ETC_FILES)
  get_filename_component(_ec_name "${_ec_file}" NAME)
  set(_ec_target "$ENV{DESTDIR}${_ec_dir}/${_ec_name}")
  set(_ec_rename "${_ec_name}")
  if(EXISTS "${_ec_target}")
    file(READ "${_ec_target}" _ec_old)
    file(READ "${_ec_file}" _ec_new)
    if(NOT _ec_old STREQUAL _ec_new)
      set(_ec_rename "${_ec_name}.new")
      message(STATUS "Kept: ${_ec_target} (edited); the new default is ${_ec_name}.new beside it")
    endif()
  endif()
  if(IS_ABSOLUTE "${_ec_dir}")
    # As CMake's own install rules do for absolute destinations (CPack reads this list).
    list(APPEND CMAKE_ABSOLUTE_DESTINATION_FILES "${_ec_dir}/${_ec_rename}")
    if(CMAKE_ERROR_ON_ABSOLUTE_INSTALL_DESTINATION)
      message(FATAL_ERROR "ABSOLUTE path INSTALL DESTINATION forbidden (by caller): ${_ec_dir}")
    endif()
  endif()
  # file(INSTALL) puts $DESTDIR in front and records the file in install_manifest.txt.
  file(INSTALL DESTINATION "${_ec_dir}" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ
       WORLD_READ RENAME "${_ec_rename}" FILES "${_ec_file}")
endforeach()
