# The config parser: every byte sequence is either a valid config or a located ConfigError.
eyecontact_fuzzer(fuzz_config SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_config.cpp
  DEPENDS eyecontact::core)
