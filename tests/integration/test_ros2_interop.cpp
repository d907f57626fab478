// The ROS 2 bridge end to end (docs/ros2.md): a real-time `eyecontactd --sim` session with the
// bridge on (Cyclone DDS) and a Fast DDS program (tests/ros2/fastdds_peer.cpp, types from
// fastddsgen on the same IDL) on loopback. The peer's samples are checked against the session's
// events.jsonl; its override must be carried out and recorded; its head poses drive
// vision.source: ros2. And with ros2.enabled: false nothing of DDS runs: no thread, no socket.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_support/events.hpp"
#include "test_support/process.hpp"
#include "test_support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using eyecontact::test_support::Process;
using eyecontact::test_support::read_events;
using eyecontact::test_support::records_so_far;
using eyecontact::test_support::slurp;
using eyecontact::test_support::TempDir;
using nlohmann::json;
namespace fs = std::filesystem;

const std::string kDaemon = EYECONTACTD_PATH;
const std::string kPeer = FASTDDS_PEER_PATH;
const fs::path kSource = EYECONTACT_SOURCE_DIR;
#ifdef EYECONTACT_SLOW_BUILD
constexpr bool kSlow = true;
#else
constexpr bool kSlow = false;
#endif

// config/sim.yaml with a short observation, the bridge on loopback in `domain`, and the head
// input `source`.
std::string sim_config(const std::string& dir, bool ros2, int domain, const std::string& source) {
  std::string yaml = slurp(kSource / "config/sim.yaml");
  yaml = std::regex_replace(yaml, std::regex("observe_s: 60"), "observe_s: 3");
  yaml = std::regex_replace(yaml, std::regex("\n  source: none[^\n]*"), "\n  source: " + source);
  yaml += "ros2:\n  enabled: " + std::string(ros2 ? "true" : "false") +
          "\n  domain_id: " + std::to_string(domain) +
          "\n  interface: lo\n  peers: 127.0.0.1\n";
  const std::string path = dir + "/sim-" + std::to_string(domain) + (ros2 ? "-on" : "-off") + ".yaml";
  std::ofstream(path) << yaml;
  return path;
}

std::vector<json> lines_of(const fs::path& file) {
  std::vector<json> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

std::vector<json> of_type(const std::vector<json>& v, const char* key, const std::string& value) {
  std::vector<json> out;
  for (const json& j : v)
    if (j.value(key, std::string()) == value) out.push_back(j);
  return out;
}

// The peer saw an uninterrupted run of `records`, from wherever discovery let it start: its
// samples are the records' last n in order (n ≥ all but `max_missed`), as `same` says.
template <class Same>
void expect_tail(const std::vector<json>& records, const std::vector<json>& samples,
                 std::size_t max_missed, Same same, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(samples.empty());
  ASSERT_LE(samples.size(), records.size());
  const std::size_t missed = records.size() - samples.size();
  EXPECT_LE(missed, max_missed) << records.size() << " records, " << samples.size() << " samples";
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!same(records[missed + i], samples[i])) {
      ADD_FAILURE() << "sample " << i << " " << samples[i].dump() << " is not record "
                    << records[missed + i].dump();
      return;
    }
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

TEST(Ros2Interop, FastDdsSeesTheSessionAndDrivesIt) {
  TempDir dir;
  constexpr int kDomain = 17;
  const std::string cfg = sim_config(dir.path(), true, kDomain, "ros2");
  const fs::path peer_out = fs::path(dir.path()) / "peer.jsonl";
  // The head the "face tracker" reports: on the seat, looking 80° to the robot's left.
  Process peer(kPeer, {"--out", peer_out.string(), "--seconds", "120", "--domain",
                       std::to_string(kDomain), "--override-on-state", "ACT:abort",
                       "--head-poses", "1.2,0.0,1.2,-80"});
  std::this_thread::sleep_for(500ms);
  Process d(kDaemon, {"--sim", "--config", cfg, "--duration", "15", "--log-dir", dir.path(),
                      "--session", "s", "--log-level", "info,ros2=debug"});
  ASSERT_EQ(d.wait_exit(120s), 0) << d.err();
  std::this_thread::sleep_for(500ms);
  peer.signal(SIGTERM);
  ASSERT_EQ(peer.wait_exit(30s), 0) << peer.err();

  const auto events = read_events(fs::path(dir.path()) / "s" / "events.jsonl");
  const auto samples = lines_of(peer_out);
  ASSERT_FALSE(samples.empty()) << "the Fast DDS peer received nothing\n" << d.err();

  // One mapping of record time to header stamps (wall time): from the first state transition,
  // then every stamp of every topic must agree with it to the record's microsecond.
  const auto states = of_type(events, "type", "state");
  const auto state_msgs = of_type(samples, "topic", "state");
  ASSERT_FALSE(states.empty());
  ASSERT_FALSE(state_msgs.empty());
  std::int64_t offset_ns = 0;
  for (const json& r : states)
    if (r["from"] == state_msgs[0]["from"] && r["to"] == state_msgs[0]["to"])
      offset_ns = state_msgs[0]["stamp_ns"].get<std::int64_t>() -
                  std::llround(r["t"].get<double>() * 1e9);
  ASSERT_NE(offset_ns, 0);
  auto same_stamp = [&](const json& rec, const json& s) {
    return std::llabs(s["stamp_ns"].get<std::int64_t>() - offset_ns -
                      std::llround(rec["t"].get<double>() * 1e9)) <= 1000;
  };
  auto deg = [](const json& j, const char* k) {
    return j[k].is_null() ? NAN : j[k].get<double>() * M_PI / 180.0;
  };
  auto near = [](double a, const json& b, double tol) {
    return b.is_null() ? std::isnan(a) : std::fabs(a - b.get<double>()) <= tol;
  };

  expect_tail(states, state_msgs, 1, [&](const json& r, const json& s) {
    return same_stamp(r, s) && r["from"] == s["from"] && r["to"] == s["to"];
  }, "state");
  // Bodies: ~10 Hz from the particle filter; the first half second may pass before discovery.
  const auto bodies = of_type(events, "type", "body");
  expect_tail(bodies, of_type(samples, "topic", "body"), 10, [&](const json& r, const json& s) {
    return same_stamp(r, s) && r["id"] == s["id"] && s["frame_id"] == "room" &&
           std::fabs(r["x"].get<double>() - s["x"].get<double>()) < 1e-9 &&
           std::fabs(r["y"].get<double>() - s["y"].get<double>()) < 1e-9 &&
           near(deg(r, "theta_deg"), s["theta_rad"], 1e-9) && r["target"] == s["target"];
  }, "body");
  const auto situations = of_type(events, "type", "situation");
  ASSERT_FALSE(situations.empty());
  expect_tail(situations, of_type(samples, "topic", "situation"), 0,
              [&](const json& r, const json& s) {
                return same_stamp(r, s) && r["situation"] == s["situation"] &&
                       near(deg(r, "alpha_deg"), s["alpha_rad"], 1e-9) &&
                       near(deg(r, "theta_deg"), s["theta_rad"], 1e-9);
              }, "situation");
  const auto actions = of_type(events, "type", "action");
  ASSERT_FALSE(actions.empty());
  expect_tail(actions, of_type(samples, "topic", "action"), 0, [&](const json& r, const json& s) {
    return same_stamp(r, s) && r["action"] == s["action"] && r["phase"] == s["phase"] &&
           r["seq"] == s["seq"];
  }, "action");

  // vision.source: ros2: the session's head is the peer's, and it goes back out on /eyecontact/head.
  const auto heads = of_type(events, "type", "head");
  ASSERT_GT(heads.size(), 20U);
  for (const json& h : heads) {
    ASSERT_TRUE(h["visible"].get<bool>()) << h.dump();
    EXPECT_NEAR(h["x"].get<double>(), 1.2, 1e-6);
    EXPECT_NEAR(h["y"].get<double>(), 0.0, 1e-6);
    EXPECT_NEAR(h["z"].get<double>(), 1.2, 1e-6);
    EXPECT_NEAR(h["yaw_deg"].get<double>(), -80.0, 0.01);
    EXPECT_NEAR(h["pitch_deg"].get<double>(), 0.0, 0.01);
  }
  // ≤ 10 Hz; as for the bodies, up to a second may pass before the peer's reader is matched (under
  // ASan with the whole suite running: 8 records).
  expect_tail(heads, of_type(samples, "topic", "head"), 10, [&](const json& r, const json& s) {
    return same_stamp(r, s) && s["visible"] == true && near(deg(r, "yaw_deg"), s["yaw_rad"], 1e-6);
  }, "head");

  // The override (abort, sent when the ladder's first action began), recorded with its source
  // and carried out: the episode ends aborted, and its record goes out on /eyecontact/episode.
  ASSERT_EQ(of_type(samples, "topic", "override_sent").size(), 1U);
  const auto ops = of_type(events, "type", "operator");
  ASSERT_EQ(ops.size(), 1U);
  EXPECT_EQ(ops[0]["source"], "ros2");
  EXPECT_EQ(ops[0]["action"], "abort");
  EXPECT_EQ(ops[0]["state"], "ACT");
  const auto episodes = of_type(events, "type", "episode");
  ASSERT_EQ(episodes.size(), 1U);
  EXPECT_EQ(episodes[0]["outcome"], "aborted");
  EXPECT_GE(episodes[0]["t"].get<double>(), ops[0]["t"].get<double>());
  expect_tail(episodes, of_type(samples, "topic", "episode"), 0, [&](const json& r, const json& s) {
    return same_stamp(r, s) && r["outcome"] == s["outcome"] && r["method"] == s["method"] &&
           r["situation"] == s["situation"] && r["actions"] == s["actions"];
  }, "episode");

  // /tf: the five frames; at a `ptu` record's stamp, the pan joint turned by its pan.
  const auto tfs = of_type(samples, "topic", "tf");
  ASSERT_GT(tfs.size(), 50U);
  std::map<std::int64_t, double> pan_at;  // stamp → pan (rad) of robot_head_pan
  for (const json& t : tfs) {
    ASSERT_EQ(t["transforms"].size(), 5U);
    std::set<std::string> children;
    for (const json& f : t["transforms"]) {
      children.insert(f["child"].get<std::string>());
      if (f["child"] == "robot_head_pan")
        pan_at[t["stamp_ns"].get<std::int64_t>()] =
            2 * std::atan2(f["qz"].get<double>(), f["qw"].get<double>());
    }
    EXPECT_EQ(children, (std::set<std::string>{"laser", "person_camera", "robot_head_base",
                                               "robot_head_pan", "robot_head_tilt"}));
  }
  std::size_t ptu_checked = 0;
  for (const json& p : of_type(events, "type", "ptu")) {
    const auto it = pan_at.lower_bound(offset_ns + std::llround(p["t"].get<double>() * 1e9) - 1000);
    if (it == pan_at.end() || std::llabs(it->first - offset_ns -
                                         std::llround(p["t"].get<double>() * 1e9)) > 1000)
      continue;
    EXPECT_NEAR(it->second, p["pan_deg"].get<double>() * M_PI / 180, 1e-4) << p.dump();
    ++ptu_checked;
  }
  EXPECT_GT(ptu_checked, 10U);

  // /scan: every scan the bridge wrote (its debug lines in operator.log) reached the peer once,
  // best effort on loopback; the latency from the scan's arrival at the host to its receipt.
  std::map<std::int64_t, std::int64_t> received;  // header stamp → arrival (session clock)
  {
    std::istringstream log(slurp(fs::path(dir.path()) / "s" / "operator.log"));
    static const std::regex line(R"(scan stamp_ns (\d+) received_ns (\d+) written_ns (\d+))");
    std::string l;
    std::smatch m;
    while (std::getline(log, l))
      if (std::regex_search(l, m, line)) received[std::stoll(m[1])] = std::stoll(m[2]);
  }
  const auto scans = of_type(samples, "topic", "scan");
  ASSERT_GT(received.size(), 100U) << "15 s of a 10 Hz laser";
  // Best effort: what was written before the peer's reader matched may be gone, and what went
  // out as the session ended; in between, on loopback, everything arrives.
  {
    std::set<std::int64_t> got;
    for (const json& s : scans) got.insert(s["stamp_ns"].get<std::int64_t>());
    ASSERT_FALSE(got.empty());
    std::size_t between = 0, missing = 0;
    for (const auto& [stamp, arrival] : received)
      if (stamp >= *got.begin() && stamp <= *got.rbegin()) {
        ++between;
        missing += got.count(stamp) ? 0 : 1;
      }
    EXPECT_LE(missing, between / 100) << missing << " of " << between << " scans lost";
    EXPECT_GE(got.size() + 20, received.size()) << "more than 2 s of scans lost at the ends";
  }
  std::vector<double> latency_ms;
  for (const json& s : scans) {
    EXPECT_EQ(s["frame_id"], "laser");
    EXPECT_EQ(s["ranges"], 682);
    EXPECT_NEAR(s["angle_min"].get<double>(), (44 - 384) * 2 * M_PI / 1024, 1e-6);
    const auto it = received.find(s["stamp_ns"].get<std::int64_t>());
    ASSERT_NE(it, received.end()) << s.dump();
    latency_ms.push_back(
        static_cast<double>(s["recv_mono_ns"].get<std::int64_t>() - it->second) / 1e6);
  }
  const double p50 = percentile(latency_ms, 0.5), p99 = percentile(latency_ms, 0.99);
  std::printf("ros2: %zu scans, arrival -> Fast DDS receipt p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
              latency_ms.size(), p50, p99, percentile(latency_ms, 1.0));
  EXPECT_GT(p50, 0.0);
  if (!kSlow) {
    EXPECT_LT(p99, 25.0) << "the target (idle machine, tools/measure-ros2) is 5 ms";
  }

  const json& end = events.back();
  ASSERT_EQ(end["type"], "session_end");
  std::printf("ros2: tick period %.3f ± %.3f ms, p99 %.3f ms, %d overruns\n",
              end["period"]["mean_ms"].get<double>(), end["period"]["stddev_ms"].get<double>(),
              end["period"]["p99_ms"].get<double>(), end["overruns"].get<int>());
  if (!kSlow) {
    EXPECT_LE(end["overruns"].get<int>(), 2);
  }
}

struct ProcessView {
  std::multiset<std::string> threads;  // names
  std::size_t udp_sockets = 0;
};

std::set<std::string> udp_inodes() {
  std::set<std::string> out;
  for (const char* f : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(f);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream w(line);
      std::string field;
      for (int i = 0; i < 10 && w >> field; ++i) {
      }
      if (!field.empty()) out.insert(field);  // the 10th column: the socket's inode
    }
  }
  return out;
}

ProcessView view(pid_t pid) {
  ProcessView v;
  const fs::path proc = "/proc/" + std::to_string(pid);
  for (const auto& t : fs::directory_iterator(proc / "task")) {
    std::string name = slurp(t.path() / "comm");
    if (!name.empty() && name.back() == '\n') name.pop_back();
    v.threads.insert(name);
  }
  const auto udp = udp_inodes();
  for (const auto& fd : fs::directory_iterator(proc / "fd")) {
    std::error_code ec;
    const std::string target = fs::read_symlink(fd.path(), ec).string();
    if (ec || target.rfind("socket:[", 0) != 0) continue;
    if (udp.count(target.substr(8, target.size() - 9))) ++v.udp_sockets;
  }
  return v;
}

TEST(Ros2Interop, OffStartsNoDdsThreadOrSocket) {
  TempDir dir;
  Process off(kDaemon, {"--sim", "--config", sim_config(dir.path(), false, 18, "none"),
                        "--duration", "6", "--log-dir", dir.path(), "--session", "off"});
  Process on(kDaemon, {"--sim", "--config", sim_config(dir.path(), true, 18, "none"),
                       "--duration", "6", "--log-dir", dir.path(), "--session", "on"});
  // Both running their loops: the first state transition is recorded.
  auto running = [&](const char* s) {
    for (const json& r : records_so_far(fs::path(dir.path()) / s / "events.jsonl"))
      if (r.value("type", "") == "state") return true;
    return false;
  };
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!(running("off") && running("on")) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(running("off") && running("on")) << off.err() << on.err();
  std::this_thread::sleep_for(500ms);
  const ProcessView v_off = view(off.pid()), v_on = view(on.pid());
  std::string names_off, names_on;
  for (const auto& n : v_off.threads) names_off += n + " ";
  for (const auto& n : v_on.threads) names_on += n + " ";
  std::printf("ros2 off: %zu threads, %zu UDP sockets (%s)\nros2 on: %zu threads, %zu UDP "
              "sockets (%s)\n", v_off.threads.size(), v_off.udp_sockets, names_off.c_str(),
              v_on.threads.size(), v_on.udp_sockets, names_on.c_str());
  EXPECT_EQ(v_off.threads.count("ros2-bridge"), 0U);
  EXPECT_EQ(v_off.udp_sockets, 0U);
  EXPECT_EQ(v_on.threads.count("ros2-bridge"), 1U);
  EXPECT_GE(v_on.udp_sockets, 2U);  // discovery and data (Cyclone DDS: unicast, one each)
  EXPECT_GE(v_on.threads.size(), v_off.threads.size() + 3);  // the bridge and Cyclone's own
  // Every thread of the session without the bridge is there with it too.
  for (const auto& n : v_off.threads) EXPECT_GE(v_on.threads.count(n), v_off.threads.count(n)) << n;
  EXPECT_EQ(off.wait_exit(60s), 0) << off.err();
  EXPECT_EQ(on.wait_exit(60s), 0) << on.err();
}

}  // namespace
