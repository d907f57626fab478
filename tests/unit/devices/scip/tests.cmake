eyecontact_test(test_scip
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_encoding.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_request.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_reply_parser.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_urg_model.cpp
  DEPENDS eyecontact::devices)
