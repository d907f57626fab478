// Operations and reliability (issue 9), on the real eyecontactd binary: the device flags and
// what --check-config makes of them, bad values, and what a killed or stopped session leaves.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "eyecontact/core/config.hpp"
#include "eyecontact/runtime/daemon.hpp"
#include "test_support/events.hpp"
#include "test_support/process.hpp"
#include "test_support/sim_config.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using test_support::Process;

const std::string kDaemon = EYECONTACTD_PATH;
#ifdef EYECONTACT_SLOW_BUILD
constexpr auto kPromptStop = 4s;  // sanitizers: the same shutdown, several times slower
constexpr auto kStartTimeout = 90s;
#else
constexpr auto kPromptStop = 1s;  // the release binary's promise (docs/operations.md, the unit's comment)
constexpr auto kStartTimeout = 30s;
#endif

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// --check-config's output: "config OK: SOURCE (sha256 HEX)\n" and the effective config.
struct Checked {
  std::string sha;
  std::string yaml;
};
Checked split_check_output(const std::string& out) {
  const auto nl = out.find('\n');
  const auto at = out.find("(sha256 ");
  if (out.rfind("config OK: ", 0) != 0 || nl == std::string::npos || at == std::string::npos)
    return {};
  return {out.substr(at + 8, 64), out.substr(nl + 1)};
}

// ---------------------------------------------------------------------------------------------
// Device flags.

TEST(DeviceFlags, HelpDocumentsThem) {
  Process help(kDaemon, {"--help"});
  ASSERT_EQ(help.wait_exit(10s), 0);
  for (const char* s : {"--laser-port PATH|none", "--ptu-port PATH|none",
                        "--camera DEVICE|FILE|none", "--head-udp PORT", "not allowed with --sim"})
    EXPECT_NE(help.out().find(s), std::string::npos) << s << "\n" << help.out();
}

TEST(DeviceFlags, CheckConfigPrintsTheOverriddenEffectiveConfig) {
  test_support::TempDir dir;
  // First what the robot config says, so that every assertion below could fail.
  Process plain(kDaemon, {"--check-config"});
  ASSERT_EQ(plain.wait_exit(10s), 0) << plain.err();
  const YAML::Node base = YAML::Load(split_check_output(plain.out()).yaml);
  ASSERT_EQ(base["devices"]["laser"]["port"].as<std::string>(), "/dev/eyecontact-laser");
  ASSERT_EQ(base["devices"]["ptu"]["port"].as<std::string>(), "/dev/eyecontact-ptu");
  ASSERT_EQ(base["vision"]["source"].as<std::string>(), "camera");
  ASSERT_EQ(base["vision"]["udp"]["port"].as<int>(), 5005);

  // A camera file whose name YAML must quote: the printed config has to stay valid YAML.
  const std::string video = dir.path() + "/run #1: lab.avi";
  Process p(kDaemon, {"--check-config", "--laser-port", "none", "--ptu-port", "/dev/ttyUSB3",
                      "--camera", video});
  ASSERT_EQ(p.wait_exit(10s), 0) << p.err();
  const Checked c = split_check_output(p.out());
  ASSERT_EQ(c.sha.size(), 64u) << p.out();
  const YAML::Node y = YAML::Load(c.yaml);
  EXPECT_EQ(y["devices"]["laser"]["port"].as<std::string>(), "none");
  EXPECT_EQ(y["devices"]["ptu"]["port"].as<std::string>(), "/dev/ttyUSB3");
  EXPECT_EQ(y["vision"]["source"].as<std::string>(), "camera");
  EXPECT_EQ(y["vision"]["camera"]["device"].as<std::string>(), video);
  EXPECT_EQ(y["devices"]["laser"]["baud"].as<int>(), 115200);  // the rest stays as configured
  EXPECT_NE(c.sha, split_check_output(plain.out()).sha);

  // The printed config is the effective config: read back as a file it gives the same sha256.
  const std::string copy = dir.path() + "/effective.yaml";
  std::ofstream(copy) << c.yaml;
  Process again(kDaemon, {"--config", copy, "--check-config"});
  ASSERT_EQ(again.wait_exit(10s), 0) << again.err();
  EXPECT_EQ(split_check_output(again.out()).sha, c.sha);

  // UDP head input, and no head input at all.
  Process udp(kDaemon, {"--check-config", "--head-udp", "6001", "--laser-port",
                        "tcp:192.168.0.10:10940"});
  ASSERT_EQ(udp.wait_exit(10s), 0) << udp.err();
  const YAML::Node u = YAML::Load(split_check_output(udp.out()).yaml);
  EXPECT_EQ(u["vision"]["source"].as<std::string>(), "udp");
  EXPECT_EQ(u["vision"]["udp"]["port"].as<int>(), 6001);
  EXPECT_EQ(u["devices"]["laser"]["port"].as<std::string>(), "tcp:192.168.0.10:10940");
  Process none(kDaemon, {"--check-config", "--camera", "none"});
  ASSERT_EQ(none.wait_exit(10s), 0) << none.err();
  const YAML::Node n = YAML::Load(split_check_output(none.out()).yaml);
  EXPECT_EQ(n["vision"]["source"].as<std::string>(), "none");
  EXPECT_EQ(n["vision"]["camera"]["device"].as<std::string>(), "/dev/video0");  // untouched

  // A config file that says udp: --camera turns the camera back on for this run.
  const std::string udp_cfg = dir.path() + "/udp.yaml";
  std::ofstream(udp_cfg) << "vision:\n  source: udp\n";
  Process cam(kDaemon, {"--config", udp_cfg, "--check-config", "--camera", "2"});
  ASSERT_EQ(cam.wait_exit(10s), 0) << cam.err();
  const YAML::Node k = YAML::Load(split_check_output(cam.out()).yaml);
  EXPECT_EQ(k["vision"]["source"].as<std::string>(), "camera");
  EXPECT_EQ(k["vision"]["camera"]["device"].as<std::string>(), "2");
}

TEST(DeviceFlags, BadValuesAreABadCommandLineExitTwoAndStartNothing) {
  test_support::TempDir dir;
  const std::string log_dir = dir.path();
  const std::vector<std::vector<std::string>> cases = {
      {"--laser-port", "ttyACM0"},               // not absolute
      {"--laser-port", "tcp:10.0.0.2:70000"},    // port out of range
      {"--laser-port", "tcp:10.0.0.2:"},
      {"--ptu-port", ""},
      {"--ptu-port", "COM3"},
      {"--head-udp", "0"},
      {"--head-udp", "65536"},
      {"--head-udp", "-5"},
      {"--head-udp", "50x"},
      {"--camera", ""},
      {"--camera", "-v"},
      {"--camera", "/dev/video1", "--head-udp", "5005"},  // two head inputs
      {"--sim", "--ptu-port", "none"},                    // --sim's devices are emulated
      {"--sim", "--camera", "none"},
      // A flag where a value belongs: CLI11 would take "--check-config" as the camera and run
      // a real session instead of checking.
      {"--camera", "--check-config"},
      {"--laser-port=", "--check-config"},
      {"--log-dir=", "--check-config"},
  };
  for (auto args : cases) {
    const std::string what = [&] {
      std::string s;
      for (const auto& a : args) s += "'" + a + "' ";
      return s;
    }();
    // If a case were wrongly accepted, it would run a short session in the temp folder.
    for (const std::string& extra : {std::string("--duration"), std::string("0.5"),
                                     std::string("--log-dir"), log_dir})
      args.push_back(extra);
    Process p(kDaemon, args);
    EXPECT_EQ(p.wait_exit(20s), 2) << what << p.err();
    EXPECT_NE(p.err().find("eyecontactd: "), std::string::npos) << what << p.err();
    EXPECT_NE(p.err().find("Try 'eyecontactd --help'"), std::string::npos) << what << p.err();
    EXPECT_TRUE(p.out().empty()) << what << p.out();
  }
  EXPECT_TRUE(fs::is_empty(dir.path())) << "a rejected command line made a session folder";
}

TEST(DeviceFlags, EffectiveConfigChecksOverridesForOtherCallersToo) {
  // run_daemon's callers other than eyecontactd get a ConfigError naming the key (exit 78).
  DaemonOptions o;
  o.laser_port = "ttyACM0";
  o.head_udp_port = 70000;
  try {
    (void)effective_config(o);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    EXPECT_EQ(e.issues()[0].file, "command line");
    EXPECT_EQ(e.issues()[0].key, "devices.laser.port");
    EXPECT_NE(e.issues()[0].message.find("--laser-port 'ttyACM0'"), std::string::npos);
    EXPECT_EQ(e.issues()[1].key, "vision.udp.port");
  }
  DaemonOptions ok;
  ok.ptu_port = "none";
  ok.head_udp_port = 7000;
  const Config c = effective_config(ok);
  EXPECT_EQ(c.devices.ptu.port, "none");
  EXPECT_EQ(c.devices.laser.port, "/dev/eyecontact-laser");
  EXPECT_EQ(c.vision.source, HeadInput::kUdp);
  EXPECT_EQ(c.vision.udp.port, 7000);
}

// ---------------------------------------------------------------------------------------------
// Crash safety: SIGKILL and SIGTERM in the middle of a real-time simulated session whose ladder
// is running (the participant never answers, so the head is turned away from home).

std::string busy_sim_config(const test_support::TempDir& dir) {
  const std::string cfg = dir.path() + "/sim.yaml";
  std::ofstream out(cfg);
  out << "session: {log_dir: " << dir.path() << ", observe_s: 1}\n"
      << "behaviour: {response_wait_s: 3.0}\n"
      << "output:\n  eyes: {display: none, record_video: false}\n  speech: {playback: false}\n"
      << "sim:\n  homing_s: 0.2\n  situation: NPFOV\n" << test_support::never_answering_response();
  return cfg;
}

// The complete lines of the record (each must be a JSON object with t and type) and what follows
// the last newline (a record cut by the kill; may be empty).
struct RecordFile {
  std::vector<nlohmann::json> records;
  std::string partial;
  std::vector<std::string> bad;  // complete lines that are not records
};
RecordFile read_record(const fs::path& file) {
  RecordFile r;
  const std::string text = read_text(file);
  std::size_t pos = 0;
  for (std::size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) {
    const std::string line = text.substr(pos, nl - pos);
    try {
      nlohmann::json j = nlohmann::json::parse(line);
      if (!j.is_object() || !j.contains("t") || !j.contains("type")) r.bad.push_back(line);
      else r.records.push_back(std::move(j));
    } catch (const nlohmann::json::parse_error&) {
      r.bad.push_back(line);
    }
  }
  r.partial = text.substr(pos);
  return r;
}

using test_support::wait_for_record;  // until a complete record satisfies a predicate

bool is_type(const nlohmann::json& e, const char* type) { return e["type"] == type; }

TEST(CrashSafety, SigkillMidSessionLeavesOnlyWholeRecordsAndAtMostOneCutLast) {
  // Killed at three moments: just started, the head turning (HT), the head shaking (HS).
  struct Moment {
    const char* name;
    bool (*reached)(const nlohmann::json&);
  };
  const Moment moments[] = {
      {"start", [](const nlohmann::json& e) { return is_type(e, "session_start"); }},
      {"HT moving", [](const nlohmann::json& e) {
         return is_type(e, "ptu") && e["moving"] == true && std::abs(e["pan_deg"].get<double>()) > 20;
       }},
      {"HS", [](const nlohmann::json& e) {
         return is_type(e, "action") && e["action"] == "HS" && e["phase"] == "start";
       }},
  };
  for (const Moment& m : moments) {
    test_support::TempDir dir;
    Process p(kDaemon, {"--sim", "--config", busy_sim_config(dir), "--duration", "60",
                        "--session", "k"});
    const fs::path folder = fs::path(dir.path()) / "k";
    ASSERT_TRUE(wait_for_record(folder / "events.jsonl", kStartTimeout, m.reached))
        << m.name << ": " << p.err();
    p.signal(SIGKILL);
    ASSERT_EQ(p.wait_exit(5s), 128 + SIGKILL) << m.name;

    const RecordFile r = read_record(folder / "events.jsonl");
    EXPECT_TRUE(r.bad.empty()) << m.name << ": " << r.bad.size() << " complete lines are not "
                               << "records, e.g. " << (r.bad.empty() ? "" : r.bad.front());
    ASSERT_FALSE(r.records.empty()) << m.name;
    EXPECT_EQ(r.records.front()["type"], "session_start") << m.name;
    for (const auto& e : r.records) EXPECT_NE(e["type"], "session_end") << m.name;  // it was killed
    // Only the last line may be cut short; if it is, it is the start of a record, not junk.
    if (!r.partial.empty()) {
      std::cout << "[          ] " << m.name << ": last line cut after " << r.partial.size()
                << " bytes\n";
      EXPECT_EQ(r.partial.front(), '{') << m.name;
    }
    std::cout << "[          ] killed at " << m.name << ": " << r.records.size()
              << " whole records, partial tail " << r.partial.size() << " bytes\n";
  }
}

TEST(CrashSafety, SigtermExitsZeroWithinOneSecondEndsTheRecordAndSendsTheHeadHome) {
  test_support::TempDir dir;
  Process p(kDaemon, {"--sim", "--config", busy_sim_config(dir), "--duration", "60",
                      "--session", "t"});
  const fs::path folder = fs::path(dir.path()) / "t";
  // The head away from home: HT under way, the measured pan well off 0.
  ASSERT_TRUE(wait_for_record(folder / "events.jsonl", kStartTimeout, [](const nlohmann::json& e) {
    return is_type(e, "ptu") && std::abs(e["pan_deg"].get<double>()) > 30;
  })) << p.err();
  const auto t0 = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  const int code = p.wait_exit(5s);
  const auto took = std::chrono::steady_clock::now() - t0;
  const double took_ms = std::chrono::duration<double, std::milli>(took).count();
  std::cout << "[          ] SIGTERM to exit: " << took_ms << " ms\n";
  RecordProperty("sigterm_exit_ms", static_cast<int>(std::lround(took_ms)));
  EXPECT_EQ(code, 0) << p.err();
  EXPECT_LT(took, kPromptStop);

  // The record is closed: whole lines only, session_end last, for the signal.
  const RecordFile r = read_record(folder / "events.jsonl");
  EXPECT_TRUE(r.bad.empty());
  EXPECT_TRUE(r.partial.empty()) << r.partial;
  ASSERT_GE(r.records.size(), 2u);
  const auto& end = r.records.back();
  EXPECT_EQ(end["type"], "session_end");
  EXPECT_EQ(end["reason"], "signal");
  EXPECT_EQ(end["signal"], SIGTERM);
  for (const auto& e : r.records) {
    if (is_type(e, "action")) {
      EXPECT_NE(e["action"], "AWAY") << "the ladder turned away itself";
    }
  }

  // ptu.log: the head was commanded away (a pan position other than 0), and the last position
  // command is home, pp0 tp0 (the driver's kHome: a move to 0,0), which the PTU accepted.
  std::istringstream log(read_text(folder / "ptu.log"));
  std::string line, last_move, reply_after_last_move;
  bool away = false, in_reply = false;
  int replies = 0;
  while (std::getline(log, line)) {
    const auto sent = line.find(" > ");
    if (sent != std::string::npos) {
      in_reply = false;
      const std::string cmd = line.substr(sent + 3);
      const auto pp = cmd.find("pp");
      if (pp != std::string::npos && pp + 2 < cmd.size() && cmd[pp + 2] != ' ') {
        last_move = cmd;
        if (cmd.find("pp0 ") == std::string::npos) away = true;
        in_reply = true;
        replies = 0;
        reply_after_last_move.clear();
      }
    } else if (in_reply && line.find(" < ") != std::string::npos && replies < 2) {
      reply_after_last_move += line.substr(line.find(" < ") + 3) + "|";
      ++replies;
    }
  }
  EXPECT_TRUE(away) << "the head never left home; the test proves nothing";
  EXPECT_NE(last_move.find("pp0 tp0"), std::string::npos) << "last position command: " << last_move;
  EXPECT_EQ(reply_after_last_move, "*|*|") << "the PTU's answer to " << last_move;
}

}  // namespace
}  // namespace eyecontact
