# PTU-D46: the host reply parser and the device side (tokenizer + model) on arbitrary bytes.
eyecontact_fuzzer(fuzz_ptu_reply SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_ptu_reply.cpp
  DEPENDS eyecontact::devices)
