// Any bytes as a session's events.jsonl for `eyecontact replay`: the timeline is built, every
// record it keeps is one whole JSON line, and folding to any time gives a snapshot whose JSON
// the page can read — never a crash or undefined behaviour.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "eyecontact/console/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace eyecontact::console;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const ReplayTimeline tl = ReplayTimeline::parse(text);
  for (const ReplayRecord& r : tl.records())
    if (r.text.find('\n') != std::string::npos) std::abort();
  for (const double t : {-1.0, 0.0, tl.duration_s() / 2, tl.duration_s(), 1e300}) {
    const std::string j = snapshot_json(tl.state_at(t));
    if (!nlohmann::json::accept(j)) std::abort();
  }
  return 0;
}
