# The UDP head-pose datagram parser and receiver (no OpenCV: eyecontact::vision_codec only).
eyecontact_fuzzer(fuzz_head_datagram SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_head_datagram.cpp
  DEPENDS eyecontact::vision_codec)
