// Any bytes as a config file: parse_config either returns a Config or throws ConfigError with
// located issues — never crashes, never another exception, never undefined behaviour.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "eyecontact/core/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const eyecontact::Config c = eyecontact::parse_config(text, "fuzz.yaml");
    // What parses must emit and parse back to the same text.
    const std::string once = eyecontact::emit_config(c);
    if (eyecontact::emit_config(eyecontact::parse_config(once, "emitted")) != once) std::abort();
  } catch (const eyecontact::ConfigError& e) {
    if (e.issues().empty()) std::abort();
  }
  return 0;
}
