#include <gtest/gtest.h>

#include <set>
#include <string>

#include "eyecontact/console/http_api.hpp"

namespace eyecontact::console {
namespace {

const std::string kToken = "0123456789abcdef0123456789abcdef";

ApiRequest get(std::string_view target, std::string_view auth = {}) {
  ApiRequest r;
  r.method = "GET";
  r.target = target;
  r.authorization = auth;
  return r;
}
const std::string kBearer = "Bearer " + kToken;

ApiRequest post(std::string_view target, std::string_view body,
                std::string_view type = "application/json") {
  ApiRequest r;
  r.method = "POST";
  r.target = target;
  r.authorization = kBearer;
  r.content_type = type;
  r.body = body;
  return r;
}

TEST(ConsoleApi, EveryPathWithoutTheTokenIs401) {
  const ConsoleApi api(kToken, /*replay=*/true);
  for (const char* path : {"/", "/index.html", "/api/state", "/api/override", "/api/replay", "/ws",
                           "/nothing", "/api/state?token=" "0123456789abcdef0123456789abcdef"}) {
    for (const char* method : {"GET", "POST", "DELETE", "HEAD"}) {
      ApiRequest r = get(path);
      r.method = method;
      const ApiDecision d = api.decide(r);
      EXPECT_EQ(d.status, 401) << method << " " << path;
      EXPECT_EQ(d.route, Route::kError);
    }
  }
  // A wrong token, one of another length, another scheme, an empty one.
  for (const char* auth : {"Bearer 0123456789abcdef0123456789abcdee", "Bearer 0123",
                           "Basic 0123456789abcdef0123456789abcdef", "Bearer ", ""})
    EXPECT_EQ(api.decide(get("/api/state", auth)).status, 401) << auth;
  EXPECT_EQ(api.decide(get("/?token=wrong")).status, 401);
  EXPECT_EQ(api.decide(get("/?token=")).status, 401);
}

TEST(ConsoleApi, TheHeaderOpensEveryPathAndTheQueryOnlyThePageAndTheWebSocket) {
  const ConsoleApi api(kToken, false);
  EXPECT_EQ(api.decide(get("/api/state", kBearer)).route, Route::kState);
  // (ApiRequest holds views: the strings they look at live as long as the request.)
  const std::string lower = "bearer " + kToken, page = "/?token=" + kToken,
                    index = "/index.html?x=1&token=" + kToken, ws_target = "/ws?token=" + kToken;
  EXPECT_EQ(api.decide(get("/api/state", lower)).route, Route::kState);
  EXPECT_EQ(api.decide(get("/", kBearer)).route, Route::kPage);
  EXPECT_EQ(api.decide(get(page)).route, Route::kPage);
  EXPECT_EQ(api.decide(get(index)).route, Route::kPage);
  ApiRequest ws = get(ws_target);
  ws.websocket_upgrade = true;
  EXPECT_EQ(api.decide(ws).route, Route::kWebSocket);
  ws.websocket_upgrade = false;
  EXPECT_EQ(api.decide(ws).status, 426);  // /ws without the upgrade
}

TEST(ConsoleApi, WrongMethodsAre405WithTheAllowedOnes) {
  const ConsoleApi api(kToken, true);
  ApiRequest r = get("/api/override", kBearer);
  ApiDecision d = api.decide(r);
  EXPECT_EQ(d.status, 405);
  EXPECT_EQ(d.allow, "POST");
  r = post("/api/state", "{}");
  d = api.decide(r);
  EXPECT_EQ(d.status, 405);
  EXPECT_EQ(d.allow, "GET");
  r = post("/", "{}");
  EXPECT_EQ(api.decide(r).status, 405);
  r.method = "PUT";
  r.target = "/api/replay";
  EXPECT_EQ(api.decide(r).status, 405);
  EXPECT_EQ(api.decide(get("/elsewhere", kBearer)).status, 404);
}

TEST(ConsoleApi, TheOverrideTakesNextOrAbortInJsonAndNothingElse) {
  const ConsoleApi api(kToken, false);
  ApiDecision d = api.decide(post("/api/override", R"({"action":"next"})"));
  EXPECT_EQ(d.route, Route::kOverride);
  EXPECT_EQ(d.override_action, OverrideAction::kNext);
  d = api.decide(post("/api/override", R"( {"action" : "abort"} )"));
  EXPECT_EQ(d.override_action, OverrideAction::kAbort);
  d = api.decide(post("/api/override", R"({"action":"next"})", "application/json; charset=utf-8"));
  EXPECT_EQ(d.route, Route::kOverride);
  for (const char* body : {"", "{", "null", "[]", "\"next\"", R"({"action":"skip"})",
                           R"({"action":1})", R"({"action":"next","x":1})", R"({})",
                           "{\"action\":\"next\"}{", "\xff\xfe"}) {
    d = api.decide(post("/api/override", body));
    EXPECT_EQ(d.status, 400) << body;
    EXPECT_NE(d.error.find("\"error\""), std::string::npos);
  }
  EXPECT_EQ(api.decide(post("/api/override", R"({"action":"next"})", "text/plain")).status, 415);
  EXPECT_EQ(api.decide(post("/api/override", R"({"action":"next"})", "")).status, 415);
  // A live session has no replay controls.
  EXPECT_EQ(api.decide(post("/api/replay", R"({"playing":true})")).status, 404);
}

TEST(ConsoleApi, ReplayControlsAreCheckedForTypeAndRange) {
  const ConsoleApi api(kToken, true);
  ApiDecision d = api.decide(post("/api/replay", R"({"playing":false,"t_s":12.5,"speed":2})"));
  ASSERT_EQ(d.route, Route::kReplay);
  EXPECT_EQ(d.replay->playing, false);
  EXPECT_DOUBLE_EQ(*d.replay->t_s, 12.5);
  EXPECT_DOUBLE_EQ(*d.replay->speed, 2.0);
  for (const char* body : {R"({})", R"({"t_s":-1})", R"({"speed":0})", R"({"speed":21})",
                           R"({"playing":"yes"})", R"({"t_s":"3"})", R"({"seek":3})"})
    EXPECT_EQ(api.decide(post("/api/replay", body)).status, 400) << body;
}

TEST(ConsoleToken, IsRandomHexOfTheAskedLengthAndComparedInFull) {
  const std::string a = random_token(), b = random_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_TRUE(same_token(a, a));
  EXPECT_FALSE(same_token(a, b));
  EXPECT_FALSE(same_token(a, a.substr(1)));
  EXPECT_THROW(ConsoleApi("", false), std::invalid_argument);
  EXPECT_EQ(query_value("/ws?a=1&token=xyz&b", "token"), "xyz");
  EXPECT_EQ(query_value("/ws?tokens=1", "token"), "");
  EXPECT_EQ(query_value("/ws", "token"), "");
}

}  // namespace
}  // namespace eyecontact::console

namespace eyecontact::console {
namespace {

TEST(ConsoleApi, RequestBytesAreParsedWithTheServersLimits) {
  const ConsoleApi api(kToken, false);
  ParsedDecision p = decide_bytes(api, "GET /api/state HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + kToken + "\r\n\r\n");
  ASSERT_TRUE(p.complete);
  EXPECT_EQ(p.parse_status, 0);
  EXPECT_EQ(p.decision.route, Route::kState);
  const std::string body = R"({"action":"abort"})";
  p = decide_bytes(api, "POST /api/override HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + kToken +
                            "\r\nContent-Type: application/json\r\nContent-Length: " +
                            std::to_string(body.size()) + "\r\n\r\n" + body);
  EXPECT_EQ(p.decision.override_action, OverrideAction::kAbort);
  p = decide_bytes(api, "POST /api/override HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n");
  EXPECT_EQ(p.parse_status, 413);
  p = decide_bytes(api, "GET / HTTP/1.1\r\nX: " + std::string(9000, 'a') + "\r\n\r\n");
  EXPECT_EQ(p.parse_status, 431);
  p = decide_bytes(api, "\x01\x02garbage\r\n\r\n");
  EXPECT_EQ(p.parse_status, 400);
  EXPECT_FALSE(decide_bytes(api, "").complete);
  // Cut off: the end of the bytes is the end of the request, which is then malformed.
  EXPECT_EQ(decide_bytes(api, "GET /api/sta").parse_status, 400);
}

}  // namespace
}  // namespace eyecontact::console
