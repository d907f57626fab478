#pragma once
// Pieces of simulation configs that several integration tests write.

#include <string>

namespace eyecontact::test_support {

// `sim.response` blocks, indented to sit under `sim:`: a participant who never answers (every
// rung of a ladder runs), or one who answers one action only.
// sim.response with every probability 0, except 1 for the action named by `always` (ht, hs,
// rt, blink) in every situation; empty: a participant who never answers.
inline std::string answering_only(const std::string& always) {
  std::string yaml = "  response:\n";
  for (const char* a : {"ht", "hs", "rt", "blink"})
    for (const char* f : {"cfov", "npfov", "fpfov", "ofov"})
      yaml += std::string("    ") + a + "_" + f + ": " + (a == always ? "1" : "0") + "\n";
  return yaml;
}
inline std::string never_answering_response() { return answering_only(""); }

}  // namespace eyecontact::test_support
