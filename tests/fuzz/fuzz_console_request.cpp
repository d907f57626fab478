// Any bytes as an HTTP request to the operator console: Beast's parser with the console's limits,
// then its decision (console/http_api.hpp) — never a crash, never undefined behaviour, and the
// decision keeps its promises: nothing but 401 without the token; a route only with what it
// needs (an override with its action, a replay control with at least one field); statuses 2xx
// or 4xx only.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "eyecontact/console/http_api.hpp"

namespace {
constexpr std::string_view kToken = "00112233445566778899aabbccddeeff";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace eyecontact::console;
  static const ConsoleApi api{std::string(kToken), /*replay=*/true};
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const ParsedDecision p = decide_bytes(api, bytes);
  if (p.complete && p.parse_status == 0) {
    const ApiDecision& d = p.decision;
    if (d.status < 200 || d.status >= 500) std::abort();
    if (bytes.find(kToken) == std::string_view::npos && d.status != 401) std::abort();
    if (d.route == Route::kOverride && !d.override_action) std::abort();
    if (d.route == Route::kReplay && (!d.replay || (!d.replay->playing && !d.replay->t_s &&
                                                     !d.replay->speed)))
      std::abort();
    if (d.route == Route::kError && d.error.empty()) std::abort();
  } else if (p.complete && p.parse_status != 400 && p.parse_status != 413 &&
             p.parse_status != 431) {
    std::abort();
  }
  // The bodies alone, as the override and the replay controls read them.
  std::string why;
  if (!parse_override(bytes, &why) && why.empty()) std::abort();
  why.clear();
  if (!parse_replay_control(bytes, &why) && why.empty()) std::abort();
  return 0;
}
