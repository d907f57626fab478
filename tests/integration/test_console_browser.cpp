// The operator console end to end (issue 19): a real-time `eyecontactd --sim --console`, a real
// headless browser (Debian's chromium) on its page, the overrides through the console and
// through the signals, and `eyecontact replay` of the session it wrote — after a seek, and over a
// truncated copy. What the page shows is read from the DOM the browser has built (the page
// writes the snapshot's time, situation and FSM state into <body data-…>), and compared with the
// records of events.jsonl at that time.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include "test_support/http_client.hpp"
#include "test_support/events.hpp"
#include "test_support/process.hpp"
#include "test_support/sim_config.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

namespace fs = std::filesystem;
namespace net = boost::asio;
using namespace std::chrono_literals;
using test_support::Process;

constexpr const char* kDaemonBin = EYECONTACTD_PATH;
constexpr const char* kToolBin = EYECONTACT_PATH;
constexpr const char* kChromium = "/usr/bin/chromium";
#if EYECONTACT_SLOW_BUILD
constexpr int kSlow = 4;
#else
constexpr int kSlow = 1;
#endif

struct Url {
  std::string full;
  int port = 0;
  std::string token;
};

std::optional<Url> parse_url(const std::string& text) {
  static const std::regex re(R"(http://127\.0\.0\.1:([0-9]+)/\?token=([0-9a-f]{32}))");
  std::smatch m;
  if (!std::regex_search(text, m, re)) return std::nullopt;
  return Url{m[0].str(), std::stoi(m[1].str()), m[2].str()};
}

// One HTTP request (Connection: close); the whole response.
std::string http(int port, const std::string& method, const std::string& target,
                 const std::string& token, const std::string& body = {}) {
  std::string r = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
  if (!token.empty()) r += "Authorization: Bearer " + token + "\r\n";
  if (method == "POST")
    r += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  r += "\r\n" + body;
  return test_support::http_exchange(port, r, 10);
}
int status(const std::string& response) { return test_support::http_status(response); }

struct Shown {
  double t_s = -1.0;
  std::string situation, fsm;
};

// The page in headless chromium, its DOM once it has drawn (2 s of virtual time).
Shown browse(const std::string& url, std::string* dom_out = nullptr) {
  // The page fills itself from the WebSocket's first snapshot. Headless chromium's virtual time
  // runs on while the socket waits, so on a loaded machine (a sanitized daemon, the suite in
  // parallel) the budget can end before that snapshot arrives: the page is then still empty
  // (data-t ""), which says nothing about the console. Ask again with a longer budget.
  Shown s;
  for (const char* budget : {"--virtual-time-budget=2000", "--virtual-time-budget=5000",
                             "--virtual-time-budget=10000"}) {
    Process browser(kChromium, {"--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                budget, "--dump-dom", url});
    EXPECT_EQ(browser.wait_exit(60s * kSlow), 0) << browser.err();
    const std::string& dom = browser.out();
    if (dom_out) *dom_out = dom;
    static const std::regex body(
        R"re(<body data-t="([0-9.]*)" data-situation="([A-Z]*)" data-fsm="([A-Z_]*)")re");
    std::smatch m;
    if (std::regex_search(dom, m, body) && !m[1].str().empty()) {
      s = Shown{std::stod(m[1].str()), m[2].str(), m[3].str()};
      break;
    }
  }
  return s;
}

// What events.jsonl says at time t: the last state's `to` and the last situation (UNKNOWN and
// IDLE before the first).
Shown recorded_at(const std::vector<nlohmann::json>& events, double t) {
  Shown s{t, "UNKNOWN", "IDLE"};
  for (const auto& e : events) {
    if (e["t"].get<double>() > t) continue;
    if (e["type"] == "state") s.fsm = e["to"].get<std::string>();
    if (e["type"] == "situation") s.situation = e["situation"].get<std::string>();
  }
  return s;
}

bool wait_for(const std::function<bool()>& done, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return done();
}

std::vector<nlohmann::json> of_type(const std::vector<nlohmann::json>& ev, const char* type) {
  std::vector<nlohmann::json> out;
  for (const auto& e : ev)
    if (e["type"] == type) out.push_back(e);
  return out;
}

TEST(Console, BrowserShowsTheLiveStateOverridesRecordAlikeAndTheReplaySeeks) {
  ASSERT_TRUE(fs::exists(kChromium)) << "the browser test needs Debian's chromium "
                                        "(tools/install-deps installs it)";
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/sim.yaml";
  // The longest ladder, nobody answering: the FSM moves between ACT and WAIT_RESPONSE for ≈ 30 s
  // (however slowly a sanitized daemon and the browser start), so each override has something to
  // cut short.
  const std::string methods = dir.path() + "/methods.yaml";
  std::ofstream(methods) << "methods:\n  M4:\n    ladder: [HT, HS, HT, HS, HT, HS, HT, HS]\n";
  std::ofstream(cfg) << "session: {log_dir: " << dir.path() << ", observe_s: 2}\n"
                     << "behaviour: {response_wait_s: 3.0, methods_file: " << methods << "}\n"
                     << "output:\n  eyes: {display: none}\n  speech: {playback: false}\n"
                     << "devices: {ptu: {accel_deg_s2: 2000}}\n"
                     << "sim:\n  homing_s: 0.2\n  situation: NPFOV\n"
                     << test_support::never_answering_response();
  Process daemon(kDaemonBin, {"--sim", "--config", cfg, "--duration", std::to_string(16 * kSlow),
                              "--session", "c", "--console", "0"});
  const fs::path folder = fs::path(dir.path()) / "c";
  const fs::path events = folder / "events.jsonl";
  ASSERT_TRUE(wait_for([&] { return fs::exists(folder / "console.url"); }, 60s)) << daemon.err();
  // console.url: one line, the URL on stderr; only the owner may read it.
  std::string line;
  std::getline(std::ifstream(folder / "console.url"), line);
  const std::optional<Url> url = parse_url(line);
  ASSERT_TRUE(url) << line;
  EXPECT_EQ(fs::status(folder / "console.url").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_TRUE(wait_for([&] { daemon.read_available(10); return daemon.err().find(url->full) != std::string::npos; }, 10s));

  // Without the token, nothing.
  for (const char* path : {"/", "/api/state", "/ws"})
    EXPECT_EQ(status(http(url->port, "GET", path, "")), 401) << path;

  // The page in a browser, once the episode runs.
  ASSERT_TRUE(wait_for([&] {
    return test_support::slurp(events).find("\"to\":\"ACT\"") != std::string::npos;
  }, 60s * kSlow));
  std::string dom;
  const Shown live = browse(url->full, &dom);
  ASSERT_GT(live.t_s, 2.0) << dom.substr(0, 3000);
  const auto so_far = test_support::records_so_far(events);
  // The state at that tick is exact; the situation may be one SRM frame behind its record.
  EXPECT_EQ(live.fsm, recorded_at(so_far, live.t_s).fsm) << "t " << live.t_s;
  EXPECT_TRUE(live.situation == recorded_at(so_far, live.t_s).situation ||
              live.situation == recorded_at(so_far, live.t_s - 0.1).situation)
      << live.situation << " at " << live.t_s;
  EXPECT_EQ(live.situation, "NPFOV");

  // Next through the console, then through SIGUSR1: the same record but for its source, and
  // each cuts the state it names short at once.
  const std::string ok = http(url->port, "POST", "/api/override", url->token, R"({"action":"next"})");
  EXPECT_EQ(status(ok), 200) << ok;
  ASSERT_TRUE(wait_for([&] { return of_type(test_support::records_so_far(events), "operator").size() == 1; }, 10s));
  std::this_thread::sleep_for(300ms);
  daemon.signal(SIGUSR1);
  ASSERT_TRUE(wait_for([&] { return of_type(test_support::records_so_far(events), "operator").size() == 2; }, 10s));
  EXPECT_EQ(status(http(url->port, "POST", "/api/override", url->token, R"({"action":"sideways"})")), 400);
  EXPECT_EQ(status(http(url->port, "GET", "/api/override", url->token)), 405);

  ASSERT_EQ(daemon.wait_exit(60s * kSlow), 0) << daemon.err();
  const auto all = test_support::read_events(events);
  const auto ops = of_type(all, "operator");
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[0]["source"], "console");
  EXPECT_EQ(ops[1]["source"], "signal");
  for (const auto& op : ops) {
    EXPECT_EQ(op["action"], "next");
    nlohmann::json same = op;
    same.erase("t");
    same.erase("source");
    same.erase("state");
    EXPECT_EQ(same, (nlohmann::json{{"type", "operator"}, {"action", "next"}}));
    bool left = false;
    for (const auto& s : of_type(all, "state"))
      left = left || (s["from"] == op["state"] && s["t"].get<double>() >= op["t"].get<double>() &&
                      s["t"].get<double>() <= op["t"].get<double>() + 0.05);
    EXPECT_TRUE(left) << op.dump();
  }

  // The replay of that session, paused, after a seek into the first HT.
  double seek_to = -1.0;
  for (const auto& a : of_type(all, "action"))
    if (a["phase"] == "start" && seek_to < 0) seek_to = a["t"].get<double>() + 0.2;
  ASSERT_GT(seek_to, 0.0);
  Process replay(kToolBin, {"replay", folder.string(), "--paused", "--console", "0"});
  ASSERT_TRUE(wait_for([&] { replay.read_available(10); return parse_url(replay.err()).has_value(); }, 30s)) << replay.err();
  const Url rurl = *parse_url(replay.err());
  EXPECT_EQ(status(http(rurl.port, "GET", "/api/state", "")), 401);
  char body[64];
  std::snprintf(body, sizeof body, R"({"t_s":%.3f})", seek_to);
  EXPECT_EQ(status(http(rurl.port, "POST", "/api/replay", rurl.token, body)), 200);
  EXPECT_EQ(status(http(rurl.port, "POST", "/api/override", rurl.token, R"({"action":"next"})")), 409);
  {
    // The laser's points from laser.scip at the replay's time.
    std::this_thread::sleep_for(300ms);
    const std::string st = http(rurl.port, "GET", "/api/state", rurl.token);
    const auto js = nlohmann::json::parse(st.substr(st.find("\r\n\r\n") + 4));
    EXPECT_GT(js["points"]["x_m"].size(), 100u);
    EXPECT_GT(js["scene"]["replay"]["scans"].get<int>(), 100);
  }
  const Shown replayed = browse(rurl.full, &dom);
  EXPECT_NEAR(replayed.t_s, seek_to, 1e-3) << dom.substr(0, 3000);
  EXPECT_EQ(replayed.fsm, recorded_at(all, seek_to).fsm);
  EXPECT_EQ(replayed.fsm, "ACT");
  EXPECT_EQ(replayed.situation, recorded_at(all, seek_to).situation);
  replay.signal(SIGINT);
  EXPECT_EQ(replay.wait_exit(30s), 0) << replay.err();

  // A session killed mid-line replays up to its last whole record.
  const fs::path cut = fs::path(dir.path()) / "cut";
  fs::create_directories(cut);
  const std::string text = test_support::slurp(events);
  const std::size_t half = text.find('\n', text.size() / 2) + 20;  // 20 bytes into a line
  std::ofstream(cut / "events.jsonl", std::ios::binary) << text.substr(0, half);
  Process truncated(kToolBin, {"replay", cut.string(), "--paused", "--start", "1000", "--console", "0"});
  ASSERT_TRUE(wait_for([&] { truncated.read_available(10); return parse_url(truncated.err()).has_value(); }, 30s)) << truncated.err();
  EXPECT_NE(truncated.err().find("1 lines skipped"), std::string::npos) << truncated.err();
  const Url turl = *parse_url(truncated.err());
  std::this_thread::sleep_for(300ms);
  const std::string state = http(turl.port, "GET", "/api/state", turl.token);
  ASSERT_EQ(status(state), 200);
  const auto j = nlohmann::json::parse(state.substr(state.find("\r\n\r\n") + 4));
  const auto whole = test_support::records_so_far(cut / "events.jsonl");
  EXPECT_EQ(j["fsm"]["state"], recorded_at(whole, 1e9).fsm);
  truncated.signal(SIGTERM);
  EXPECT_EQ(truncated.wait_exit(30s), 0);
}

}  // namespace
}  // namespace eyecontact
