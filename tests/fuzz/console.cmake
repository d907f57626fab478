# The operator console: its request parsing and decisions, and the replay's reading of a record.
eyecontact_fuzzer(fuzz_console_request SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_console_request.cpp
  DEPENDS eyecontact::console)
eyecontact_fuzzer(fuzz_console_replay SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_console_replay.cpp
  DEPENDS eyecontact::console)
