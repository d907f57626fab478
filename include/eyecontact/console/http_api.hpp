#pragma once
// The operator console's HTTP API as a deterministic function: a request's method, target,
// Authorization header, upgrade wish and body in; what to answer out (a status and body, or a
// route the server shell completes: the page, the state, an override, a replay control, a
// WebSocket upgrade). No sockets, no clock, no threads: unit-tested and fuzzed
// (tests/fuzz/fuzz_console_request.cpp); src/console/server.cpp is the shell around it.
//
// Access (docs/console.md): every request carries the session's token, as
// `Authorization: Bearer TOKEN`, or — for the page and the WebSocket only, which a browser opens
// from a URL and cannot give headers — as `?token=TOKEN` in the URL. Without it: 401, on every
// path. State changes are POSTs with a JSON body (application/json); there are no cookies, so
// another site's page cannot make a browser act for the operator.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace eyecontact::console {

// The largest request body and header block the shell reads (a bigger one gets 413 / 431).
inline constexpr std::size_t kMaxBodyBytes = 4096;
inline constexpr std::size_t kMaxHeaderBytes = 8192;

enum class OverrideAction { kNext, kAbort };
std::string_view to_string(OverrideAction a);

// A replay's controls (POST /api/replay): any of them, at least one.
struct ReplayControl {
  std::optional<bool> playing;
  std::optional<double> t_s;    // seek to this session time (s, ≥ 0)
  std::optional<double> speed;  // 0.1 … 20 times real time
};

struct ApiRequest {
  std::string_view method;  // as sent, e.g. "GET"
  std::string_view target;  // path and query, e.g. "/ws?token=…"
  std::string_view authorization;  // the Authorization header's value ("" when absent)
  std::string_view content_type;   // the Content-Type header's value
  bool websocket_upgrade = false;  // Upgrade: websocket (and Connection: upgrade)
  std::string_view body;
};

enum class Route { kError, kPage, kState, kOverride, kReplay, kWebSocket };

struct ApiDecision {
  Route route = Route::kError;
  int status = 200;
  std::string error;  // kError: the JSON body, {"error": "..."}
  std::string allow;  // 405: the methods allowed on the path
  std::optional<OverrideAction> override_action;
  std::optional<ReplayControl> replay;
};

class ConsoleApi {
 public:
  // `token`: the session's access token; `replay`: POST /api/replay exists (eyecontact replay).
  ConsoleApi(std::string token, bool replay);

  ApiDecision decide(const ApiRequest& request) const;
  const std::string& token() const { return token_; }

 private:
  bool authorised(const ApiRequest& r, bool query_allowed) const;
  std::string token_;
  bool replay_;
};

// The bytes of one whole request, parsed as the server parses what it reads (Beast's parser
// with the limits above) and decided: for the tests and the fuzzer. `status` 0 with
// `complete` false: more bytes would be needed.
struct ParsedDecision {
  bool complete = false;
  int parse_status = 0;  // 400 / 413 / 431 when the bytes are not an acceptable request
  ApiDecision decision;  // when complete and parse_status is 0
};
ParsedDecision decide_bytes(const ConsoleApi& api, std::string_view bytes);

// The pieces, for the tests and the fuzzer. The body of POST /api/override:
// {"action": "next"} or {"action": "abort"}; nothing when it is anything else (*why says what).
std::optional<OverrideAction> parse_override(std::string_view body, std::string* why);
// The body of POST /api/replay: {"playing": bool, "t_s": number, "speed": number}, any of them.
std::optional<ReplayControl> parse_replay_control(std::string_view body, std::string* why);
// Equal strings, in time that does not depend on where they differ.
bool same_token(std::string_view a, std::string_view b);
// A token of `bytes` random bytes as lowercase hex (getrandom; throws std::runtime_error when the
// kernel has none to give).
std::string random_token(std::size_t bytes = 16);
// The value of `key` in the target's query string ("" when absent).
std::string_view query_value(std::string_view target, std::string_view key);

}  // namespace eyecontact::console
