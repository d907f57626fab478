#pragma once
// Pieces of simulation configs that several integration tests write.

#include <string>

namespace eyecontact::test_support {

// The `sim.response` block of a participant who never answers any action in any situation, so
// that every rung of a ladder runs. Indented to sit under `sim:`.
inline std::string never_answering_response() {
  std::string yaml = "  response:\n";
  for (const char* a : {"ht", "hs", "rt", "blink"})
    for (const char* f : {"cfov", "npfov", "fpfov", "ofov"})
      yaml += std::string("    ") + a + "_" + f + ": 0\n";
  return yaml;
}

}  // namespace eyecontact::test_support
