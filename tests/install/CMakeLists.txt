# Operations (issue 9): the install tree, the DEB, the udev rules. Shell checks, like
# tools/verify-unit; exit 77 is a skip (a tool this machine lacks).

# `cmake --install` into a scratch prefix and a DESTDIR. Both this and the DEB write
# install_manifest.txt in the build tree: never at the same time.
add_test(NAME install_tree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-install-tree ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_tree PROPERTIES LABELS unit TIMEOUT 300 RESOURCE_LOCK install_manifest)

# The DEB, made by cpack and read back with dpkg-deb.
add_test(NAME deb_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-deb ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# cpack compresses the whole install tree: minutes, not seconds, beside other tests on 2 cores.
set_tests_properties(deb_package PROPERTIES LABELS package TIMEOUT 300 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK install_manifest)

# The udev rules through udev's own parser (tools/verify-udev-rules says how, and what it cannot
# check), and the checker rejects what it should.
add_test(NAME udev_rules_parse
         COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-udev-rules)
add_test(NAME udev_rules_check_rejects_typo
         COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-udev-rules ${PROJECT_SOURCE_DIR}/tests/data/udev-typo.rules)
add_test(NAME udev_rules_check_rejects_unknown_group
         COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-udev-rules ${PROJECT_SOURCE_DIR}/tests/data/udev-unknown-group.rules)
set_tests_properties(udev_rules_check_rejects_typo PROPERTIES
                     PASS_REGULAR_EXPRESSION "udev-typo.rules:2 Invalid key 'ATRS'")
set_tests_properties(udev_rules_check_rejects_unknown_group PROPERTIES
                     PASS_REGULAR_EXPRESSION "udev-unknown-group.rules:2 Unknown group 'eyecontacts'")
set_tests_properties(udev_rules_parse udev_rules_check_rejects_typo
                     udev_rules_check_rejects_unknown_group PROPERTIES
                     LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)

# The manual pages (docs/man/) as man(1) renders them: no groff warning, a NAME line, the usual
# sections, nothing wider than 80 columns. man-db and groff-base come from tools/install-deps.
foreach(page eyecontactd.8 eyecontact.1 eyecontact-review.1)
  string(REGEX REPLACE "\\.[1-9]$" "" name ${page})
  add_test(NAME man_page_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-man-page ${PROJECT_SOURCE_DIR}/docs/man/${page})
  set_tests_properties(man_page_${name} PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
endforeach()
