eyecontact_test(test_serial
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_links.cpp
  DEPENDS eyecontact::devices
  LABELS threaded)
