# SCIP 2.0: the host-side reply parser/decoders and the sensor-side request parser/device model.
eyecontact_fuzzer(fuzz_scip_reply SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_scip_reply.cpp
  DEPENDS eyecontact::devices)
