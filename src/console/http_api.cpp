#include "eyecontact/console/http_api.hpp"

#include <sys/random.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <nlohmann/json.hpp>

namespace eyecontact::console {

namespace {

using nlohmann::json;

std::string error_json(std::string_view message) {
  return json{{"error", std::string(message)}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

ApiDecision error(int status, std::string_view message, std::string allow = {}) {
  ApiDecision d;
  d.route = Route::kError;
  d.status = status;
  d.error = error_json(message);
  d.allow = std::move(allow);
  return d;
}

std::string_view path_of(std::string_view target) {
  return target.substr(0, target.find('?'));
}

// Case-insensitive prefix test (the auth scheme's name is case-insensitive, RFC 7235).
bool starts_with_nocase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    char a = s[i], b = prefix[i];
    if (a >= 'A' && a <= 'Z') a = static_cast<char>(a - 'A' + 'a');
    if (b >= 'A' && b <= 'Z') b = static_cast<char>(b - 'A' + 'a');
    if (a != b) return false;
  }
  return true;
}

bool json_media_type(std::string_view ct) {
  const std::string_view type = ct.substr(0, ct.find(';'));
  std::string_view t = type;
  while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
  return starts_with_nocase(t, "application/json") && t.size() == 16;
}

std::optional<json> parse_object(std::string_view body, std::string* why) {
  json j = json::parse(body.begin(), body.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    if (why) *why = "the body is not JSON";
    return std::nullopt;
  }
  if (!j.is_object()) {
    if (why) *why = "the body must be a JSON object";
    return std::nullopt;
  }
  return j;
}

}  // namespace

std::string_view to_string(OverrideAction a) {
  return a == OverrideAction::kAbort ? "abort" : "next";
}

bool same_token(std::string_view a, std::string_view b) {
  // The length is not secret (every token has the same); the content is compared in full.
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff = static_cast<unsigned char>(diff | (static_cast<unsigned char>(a[i]) ^
                                              static_cast<unsigned char>(b[i])));
  return diff == 0;
}

std::string random_token(std::size_t bytes) {
  std::vector<unsigned char> raw(bytes);
  std::size_t got = 0;
  while (got < bytes) {
    const ssize_t n = getrandom(raw.data() + got, bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("getrandom failed: no random bytes for the console's token");
    }
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes * 2);
  for (const unsigned char c : raw) {
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 0xf]);
  }
  return out;
}

std::string_view query_value(std::string_view target, std::string_view key) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    const std::size_t eq = item.find('=');
    if (item.substr(0, eq) == key) return eq == std::string_view::npos ? std::string_view{}
                                                                        : item.substr(eq + 1);
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return {};
}

std::optional<OverrideAction> parse_override(std::string_view body, std::string* why) {
  const std::optional<json> j = parse_object(body, why);
  if (!j) return std::nullopt;
  for (const auto& [key, value] : j->items())
    if (key != "action") {
      if (why) *why = "unknown key '" + key + "'; allowed: action";
      return std::nullopt;
    }
  const auto it = j->find("action");
  if (it == j->end() || !it->is_string()) {
    if (why) *why = "'action' must be \"next\" or \"abort\"";
    return std::nullopt;
  }
  const std::string& a = it->get_ref<const std::string&>();
  if (a == "next") return OverrideAction::kNext;
  if (a == "abort") return OverrideAction::kAbort;
  if (why) *why = "'action' must be \"next\" or \"abort\"";
  return std::nullopt;
}

std::optional<ReplayControl> parse_replay_control(std::string_view body, std::string* why) {
  const std::optional<json> j = parse_object(body, why);
  if (!j) return std::nullopt;
  ReplayControl c;
  for (const auto& [key, value] : j->items()) {
    if (key == "playing") {
      if (!value.is_boolean()) {
        if (why) *why = "'playing' must be true or false";
        return std::nullopt;
      }
      c.playing = value.get<bool>();
    } else if (key == "t_s") {
      if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0) {
        if (why) *why = "'t_s' must be a number of seconds >= 0";
        return std::nullopt;
      }
      c.t_s = value.get<double>();
    } else if (key == "speed") {
      if (!value.is_number() || !(value.get<double>() >= 0.1 && value.get<double>() <= 20.0)) {
        if (why) *why = "'speed' must be a number from 0.1 to 20";
        return std::nullopt;
      }
      c.speed = value.get<double>();
    } else {
      if (why) *why = "unknown key '" + key + "'; allowed: playing, t_s, speed";
      return std::nullopt;
    }
  }
  if (!c.playing && !c.t_s && !c.speed) {
    if (why) *why = "give at least one of playing, t_s, speed";
    return std::nullopt;
  }
  return c;
}

ParsedDecision decide_bytes(const ConsoleApi& api, std::string_view bytes) {
  namespace http = boost::beast::http;
  http::request_parser<http::string_body> parser;
  parser.header_limit(static_cast<std::uint32_t>(kMaxHeaderBytes));
  parser.body_limit(kMaxBodyBytes);
  parser.eager(true);
  boost::beast::error_code ec;
  ParsedDecision out;
  while (!bytes.empty() && !parser.is_done()) {
    const std::size_t used = parser.put(boost::asio::buffer(bytes.data(), bytes.size()), ec);
    if (ec == http::error::need_more) {
      ec = {};
      break;
    }
    if (ec) break;
    if (used == 0) break;
    bytes.remove_prefix(used);
  }
  if (!ec && !parser.is_done()) {
    if (!parser.got_some()) return out;
    parser.put_eof(ec);  // the end of what was sent
    if (!ec && !parser.is_done()) return out;
  }
  out.complete = true;
  if (ec) {
    out.parse_status = ec == http::error::body_limit ? 413 : ec == http::error::header_limit ? 431 : 400;
    return out;
  }
  const auto& req = parser.get();
  const auto view = [](boost::beast::string_view s) { return std::string_view(s.data(), s.size()); };
  ApiRequest r;
  r.method = view(req.method_string());
  r.target = view(req.target());
  r.authorization = view(req[http::field::authorization]);
  r.content_type = view(req[http::field::content_type]);
  r.websocket_upgrade = boost::beast::websocket::is_upgrade(req);
  r.body = req.body();
  out.decision = api.decide(r);
  return out;
}

ConsoleApi::ConsoleApi(std::string token, bool replay) : token_(std::move(token)), replay_(replay) {
  if (token_.empty()) throw std::invalid_argument("the console's token must not be empty");
}

bool ConsoleApi::authorised(const ApiRequest& r, bool query_allowed) const {
  static constexpr std::string_view kBearer = "Bearer ";
  if (starts_with_nocase(r.authorization, kBearer)) {
    std::string_view given = r.authorization.substr(kBearer.size());
    while (!given.empty() && given.front() == ' ') given.remove_prefix(1);
    while (!given.empty() && given.back() == ' ') given.remove_suffix(1);
    if (same_token(given, token_)) return true;
  }
  return query_allowed && same_token(query_value(r.target, "token"), token_);
}

ApiDecision ConsoleApi::decide(const ApiRequest& r) const {
  const std::string_view path = path_of(r.target);
  const bool page = path == "/" || path == "/index.html";
  const bool ws = path == "/ws";
  if (!authorised(r, page || ws))
    return error(401, "a valid access token is needed: Authorization: Bearer TOKEN (the page and "
                      "/ws also take ?token=TOKEN)");
  const bool get = r.method == "GET";
  if (page) {
    if (!get && r.method != "HEAD") return error(405, "the page is read with GET", "GET, HEAD");
    ApiDecision d;
    d.route = Route::kPage;
    return d;
  }
  if (path == "/api/state") {
    if (!get) return error(405, "/api/state is read with GET", "GET");
    ApiDecision d;
    d.route = Route::kState;
    return d;
  }
  if (ws) {
    if (!get) return error(405, "/ws is opened with GET and Upgrade: websocket", "GET");
    if (!r.websocket_upgrade) return error(426, "/ws is a WebSocket: send Upgrade: websocket");
    ApiDecision d;
    d.route = Route::kWebSocket;
    return d;
  }
  const bool override_path = path == "/api/override";
  if (override_path || (replay_ && path == "/api/replay")) {
    if (r.method != "POST") return error(405, std::string(path) + " takes POST", "POST");
    if (!json_media_type(r.content_type))
      return error(415, "the body must be JSON (Content-Type: application/json)");
    std::string why;
    ApiDecision d;
    if (override_path) {
      d.override_action = parse_override(r.body, &why);
      if (!d.override_action) return error(400, why);
      d.route = Route::kOverride;
    } else {
      d.replay = parse_replay_control(r.body, &why);
      if (!d.replay) return error(400, why);
      d.route = Route::kReplay;
    }
    return d;
  }
  return error(404, "no such path; the console has /, /api/state, /api/override" +
                        std::string(replay_ ? ", /api/replay" : "") + " and /ws");
}

}  // namespace eyecontact::console
