eyecontact_test(test_ptu
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_encode.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_reply_parser.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_device_codec.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_motion.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_model.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ptu_conversions.cpp
  DEPENDS eyecontact::devices)
