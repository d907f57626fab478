# The DEB (CPack): package `eyecontact`, the install rules of CMakeLists.txt under the prefix
# /usr (so /usr/bin/eyecontactd, as the unit says) and /etc/eyecontact. Make it with
#   cpack --config build/release/CPackConfig.cmake -B build/release/package
# Depends: what dpkg-shlibdeps finds the binaries linked against, plus the data files that
# config/eyecontact.yaml names (the dlib model, OpenCV's cascades) and systemd (sysusers).

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME eyecontact)
set(CPACK_PACKAGE_VENDOR "eyecontact")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time daemon that makes eye contact with a person proactively")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "eyecontactd tracks a person's body (Hokuyo URG-04LX) and head (camera), recognises where\n"
       "they look relative to the robot and runs the study condition's attention-capture ladder\n"
       "on a PTU-D46 head, with projected eyes and speech; one session folder per run.")
set(CPACK_PACKAGE_CONTACT "eyecontact maintainers <root@localhost>")
set(EYECONTACT_DEB_MAINTAINER "${CPACK_PACKAGE_CONTACT}" CACHE STRING
    "Maintainer: field of the DEB (the lab's name and address)")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${EYECONTACT_DEB_MAINTAINER}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # eyecontact_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)                # the debug info stays in the build tree
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libdlib-data, opencv-data, systemd")
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/eyecontact-review)
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
      "udev, python3, python3-numpy, python3-pandas, python3-matplotlib, python3-scipy, python3-statsmodels")
else()
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "udev")
endif()

# conffiles: dpkg keeps a lab's edits of these on upgrade (and asks).
set(_ec_conffiles ${CMAKE_CURRENT_BINARY_DIR}/deb/conffiles)
file(WRITE ${_ec_conffiles} "/etc/eyecontact/eyecontact.yaml\n/etc/eyecontact/session.env\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${_ec_conffiles}
    ${PROJECT_SOURCE_DIR}/packaging/deb/postinst
    ${PROJECT_SOURCE_DIR}/packaging/deb/prerm
    ${PROJECT_SOURCE_DIR}/packaging/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
# Debian policy (§12.1): manual pages in a package are compressed with gzip -9n. cpack runs this
# on its staging tree, after installing and before making the DEB; `cmake --install` keeps them
# as written.
set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/cmake/CompressManPages.cmake)

# `make package_source` would otherwise pack the build trees and fetched models too.
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/build/" "/\\\\.git/" "/sessions/" "/models/" "__pycache__")

include(CPack)
