// Runs the real eyecontactd binary: command line, config errors, session folders, signals,
// systemd notification, fast simulation.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "test_support/notify_socket.hpp"
#include "test_support/events.hpp"
#include "test_support/process.hpp"
#include "test_support/sim_config.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using test_support::Process;
using test_support::read_events;

const std::string kDaemon = EYECONTACTD_PATH;
#ifdef EYECONTACT_SLOW_BUILD
constexpr auto kPromptStop = 4s;  // sanitizers: the same shutdown, several times slower
// A robot start with the vision models: dlib's 100 MB predictor is parsed by instrumented
// template code, which under ThreadSanitizer on a loaded CI machine took over a minute.
constexpr auto kRobotRunLimit = 240s;
#else
constexpr auto kPromptStop = 1s;  // the release binary's promise
constexpr auto kRobotRunLimit = 60s;
#endif


// Waits until a line of the session's record contains `needle`.
bool wait_for_line(const fs::path& events, const std::string& needle,
                   std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(events);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find(needle) != std::string::npos) return true;
    }
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// Waits until the session's record shows the loop running (its first `state` record), so a
// signal hits a running session however slowly the binary starts (sanitizer builds).
bool wait_until_running(const fs::path& events, std::chrono::milliseconds timeout) {
  return wait_for_line(events, "\"type\":\"state\"", timeout);
}

// A config whose observation lasts 0.5 s: the FSM, which runs on the loop, leaves OBSERVE 15 loop
// periods after the first tick, and its `state` record says so.
std::string short_observation_config(const std::string& dir) {
  const std::string cfg = dir + "/observe.yaml";
  std::ofstream(cfg) << "session: {observe_s: 0.5}\n";
  return cfg;
}
// Waits until the loop has run through the observation (15 periods).
bool wait_until_observed(const fs::path& events, std::chrono::milliseconds timeout) {
  return wait_for_line(events, "\"from\":\"OBSERVE\"", timeout);
}

fs::path only_session(const std::string& log_dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(log_dir)) found.push_back(e.path());
  EXPECT_EQ(found.size(), 1u);
  return found.empty() ? fs::path() : found[0];
}

TEST(Daemon, HelpAndVersionExitZero) {
  Process help(kDaemon, {"--help"});
  EXPECT_EQ(help.wait_exit(10s), 0);
  for (const char* flag : {"--config", "--condition", "--participant", "--session", "--log-dir",
                           "--duration", "--sim", "--fast", "--seed", "--situation",
                           "--check-config", "--version", "--log-level", "Exit codes"}) {
    EXPECT_NE(help.out().find(flag), std::string::npos) << flag;
  }
  Process version(kDaemon, {"--version"});
  EXPECT_EQ(version.wait_exit(10s), 0);
  EXPECT_EQ(version.out().rfind("eyecontactd ", 0), 0u);
}

TEST(Daemon, BadFlagsGetAOneLineErrorAUsageHintAndExitTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {"--bogus"},
      {"--condition", "M5"},
      {"--duration", "-3"},
      {"--duration", "abc"},
      {"--fast"},                       // needs --sim
      {"--situation", "OFOV"},          // needs --sim
      {"--sim", "--situation", "SIDEWAYS"},
      {"--participant", "../etc"},
      {"--seed", "minus-one"},
      {"--log-level", "loud"},
      {"--log-level", "info,lasr=debug"},
  };
  for (const auto& args : cases) {
    Process p(kDaemon, args);
    EXPECT_EQ(p.wait_exit(10s), 2) << args[0];
    EXPECT_NE(p.err().find("eyecontactd: "), std::string::npos) << p.err();
    EXPECT_NE(p.err().find("Try 'eyecontactd --help'"), std::string::npos) << p.err();
    EXPECT_TRUE(p.out().empty());
  }
}

TEST(Daemon, ConfigErrorsRefuseToStartWithExit78AndNameFileLineKey) {
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/bad.yaml";
  std::ofstream(cfg) << "session:\n  condition: M4\nloop:\n  rate_hz: 30\n  rate: 40\n";
  Process p(kDaemon, {"--config", cfg, "--log-dir", dir.path() + "/logs"});
  EXPECT_EQ(p.wait_exit(10s), 78);
  EXPECT_NE(p.err().find(cfg + ":5:3: loop.rate: unknown key"), std::string::npos) << p.err();
  EXPECT_FALSE(fs::exists(dir.path() + "/logs"));  // refused before touching anything

  Process missing(kDaemon, {"--config", dir.path() + "/nope.yaml"});
  EXPECT_EQ(missing.wait_exit(10s), 78);
  EXPECT_NE(missing.err().find("nope.yaml"), std::string::npos);
}

TEST(Daemon, CheckConfigPrintsTheEffectiveConfig) {
  Process p(kDaemon, {"--sim", "--check-config", "--condition", "M2", "--duration", "7"});
  EXPECT_EQ(p.wait_exit(10s), 0) << p.err();
  EXPECT_NE(p.out().find("config OK"), std::string::npos);
  EXPECT_NE(p.out().find("condition: M2"), std::string::npos) << p.out();
  EXPECT_NE(p.out().find("duration_s: 7"), std::string::npos) << p.out();
}

// OpenCV's camera, window and video code is a plugin (include/eyecontact/media/media.hpp): a
// simulated session never loads it (a plugin path that does not exist would be warned about),
// and a robot config's check names the one the daemon would load.
TEST(Daemon, ASimulatedSessionNeverLoadsTheMediaPluginTheRobotsCheckNamesIt) {
  test_support::TempDir dir;
  const std::string missing = dir.path() + "/missing/eyecontact-media.so";
  Process sim(kDaemon, {"--sim", "--fast", "--duration", "5", "--log-dir", dir.path()},
              {{"EYECONTACT_MEDIA_PLUGIN", missing}}, dir.path());
  ASSERT_EQ(sim.wait_exit(30s), 0) << sim.err();
  std::ifstream log(only_session(dir.path()) / "operator.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("session"), std::string::npos);
  EXPECT_EQ(text.find("media"), std::string::npos) << text;
  EXPECT_EQ(sim.err().find("media"), std::string::npos) << sim.err();

  Process robot(kDaemon, {"--check-config"}, {{"EYECONTACT_MEDIA_PLUGIN", ""}});
  ASSERT_EQ(robot.wait_exit(10s), 0) << robot.err();
  const auto at = robot.err().find("media plugin: ");
  ASSERT_NE(at, std::string::npos) << robot.err();
  const std::string path =
      robot.err().substr(at + 14, robot.err().find('\n', at) - at - 14);
  EXPECT_TRUE(fs::exists(path)) << path;

  Process without(kDaemon, {"--check-config"}, {{"EYECONTACT_MEDIA_PLUGIN", missing}});
  ASSERT_EQ(without.wait_exit(10s), 0) << without.err();  // a warning: the daemon survives it
  EXPECT_NE(without.err().find("warning: no media plugin"), std::string::npos) << without.err();
  EXPECT_NE(without.err().find(missing + ": no such file"), std::string::npos) << without.err();
}

TEST(Daemon, FastSimulationWritesACompleteSessionFolder) {
  test_support::TempDir dir;
  Process p(kDaemon, {"--sim", "--fast", "--duration", "20", "--seed", "9", "--condition", "M3",
                      "--situation", "FPFOV", "--participant", "P12", "--log-dir", dir.path()},
            {}, dir.path());
  ASSERT_EQ(p.wait_exit(30s), 0) << p.err();
  const fs::path folder = only_session(dir.path());
  EXPECT_TRUE(fs::exists(folder / "config.yaml"));
  EXPECT_TRUE(fs::exists(folder / "operator.log"));
  const auto events = read_events(folder / "events.jsonl");
  ASSERT_GE(events.size(), 2u);
  const auto& start = events.front();
  EXPECT_EQ(start["type"], "session_start");
  EXPECT_EQ(start["condition"], "M3");
  EXPECT_EQ(start["participant"], "P12");
  EXPECT_EQ(start["seed"], 9);
  EXPECT_EQ(start["sim"], true);
  EXPECT_EQ(start["situation"], "FPFOV");
  EXPECT_EQ(start["config_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(start["session"], folder.filename().string());
  const auto& end = events.back();
  EXPECT_EQ(end["type"], "session_end");
  EXPECT_EQ(end["reason"], "duration");
  EXPECT_DOUBLE_EQ(end["t"].get<double>(), 20.0);  // virtual time: exact
  EXPECT_EQ(end["ticks"], 601);                     // 0 … 20 s at 30 Hz
  EXPECT_EQ(end["overruns"], 0);
  EXPECT_EQ(end["records_lost"], 0);
  for (const auto& e : events) {
    EXPECT_TRUE(e.contains("t"));
    EXPECT_TRUE(e.contains("type"));
  }
}

TEST(Daemon, SigtermEndsTheSessionWithinOneSecondWithTheRecordClosed) {
  test_support::TempDir dir;
  Process p(kDaemon, {"--sim", "--config", short_observation_config(dir.path()), "--duration",
                      "60", "--log-dir", dir.path(), "--session", "s1"});
  // Signalled with more than 5 ticks behind it: the loop has run through its 15-period
  // observation.
  ASSERT_TRUE(wait_until_observed(fs::path(dir.path()) / "s1" / "events.jsonl", 60s)) << p.err();
  const auto t0 = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  const int code = p.wait_exit(5s);
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(code, 0) << p.err();
  EXPECT_LT(took, kPromptStop);
  const auto events = read_events(fs::path(dir.path()) / "s1" / "events.jsonl");
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events.back()["type"], "session_end");
  EXPECT_EQ(events.back()["reason"], "signal");
  EXPECT_EQ(events.back()["signal"], SIGTERM);
  EXPECT_GT(events.back()["ticks"].get<int>(), 5);
}

TEST(Daemon, SigintToo) {
  test_support::TempDir dir;
  Process p(kDaemon, {"--sim", "--duration", "60", "--log-dir", dir.path(), "--session", "s2"});
  ASSERT_TRUE(wait_until_running(fs::path(dir.path()) / "s2" / "events.jsonl", 60s)) << p.err();
  p.signal(SIGINT);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(p.wait_exit(30s), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, kPromptStop);
  const auto events = read_events(fs::path(dir.path()) / "s2" / "events.jsonl");
  EXPECT_EQ(events.back()["reason"], "signal");
}

TEST(Daemon, SigkillLeavesOnlyCompleteRecords) {
  test_support::TempDir dir;
  Process p(kDaemon, {"--sim", "--config", short_observation_config(dir.path()), "--duration",
                      "60", "--log-dir", dir.path(), "--session", "k"});
  // Killed mid-session, with records written by the running loop behind it.
  ASSERT_TRUE(wait_until_observed(fs::path(dir.path()) / "k" / "events.jsonl", 60s)) << p.err();
  p.signal(SIGKILL);
  EXPECT_EQ(p.wait_exit(5s), 128 + SIGKILL);
  std::ifstream in(fs::path(dir.path()) / "k" / "events.jsonl");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');  // every record is one write(): no torn last line
  const auto events = read_events(fs::path(dir.path()) / "k" / "events.jsonl");
  EXPECT_EQ(events.front()["type"], "session_start");
}

TEST(Daemon, ReusedSessionIdIsRefusedAndUnwritableLogDirIsAClearError) {
  test_support::TempDir dir;
  {
    Process p(kDaemon, {"--sim", "--fast", "--duration", "1", "--log-dir", dir.path(),
                        "--session", "same"});
    EXPECT_EQ(p.wait_exit(20s), 0);
  }
  Process again(kDaemon, {"--sim", "--fast", "--duration", "1", "--log-dir", dir.path(),
                          "--session", "same"});
  EXPECT_EQ(again.wait_exit(20s), 73);
  EXPECT_NE(again.err().find("exists already"), std::string::npos) << again.err();

  const std::string file = dir.path() + "/a-file";
  std::ofstream(file) << "x";
  Process blocked(kDaemon, {"--sim", "--fast", "--duration", "1", "--log-dir", file + "/logs"});
  EXPECT_EQ(blocked.wait_exit(20s), 73);
  EXPECT_NE(blocked.err().find("cannot create the session folder"), std::string::npos)
      << blocked.err();
}

TEST(Daemon, TellsSystemdWhenReadyAndFeedsTheWatchdogFromTheLoop) {
  test_support::TempDir dir;
  test_support::NotifySocket sock;
  // 10 s: under ThreadSanitizer on a loaded machine the start-up before READY can take most of a
  // shorter session, leaving the loop too few periods to ping in.
  Process p(kDaemon, {"--sim", "--duration", "10", "--log-dir", dir.path()},
            {{"NOTIFY_SOCKET", sock.path()}, {"WATCHDOG_USEC", "400000"}, {"WATCHDOG_PID", ""}});
  // Hang guards, not bounds: a sanitized daemon on a loaded machine takes seconds to load its
  // libraries before it can say READY; the ping rate is what the rest of the test checks.
  EXPECT_TRUE(sock.wait_for("READY=1", 60s));
  EXPECT_TRUE(sock.wait_for("WATCHDOG=1", 10s));
  const auto rest = sock.read_all(1500ms);
  int pings = 0;
  for (const auto& m : rest) pings += m == "WATCHDOG=1";
  EXPECT_GE(pings, 2);  // every ~200 ms while the loop runs
  EXPECT_EQ(rest.empty() ? "" : rest.back(), "STOPPING=1");
  EXPECT_EQ(p.wait_exit(5s), 0);
}

TEST(Daemon, LogLevelsComeFromTheFlagOrSpdlogLevel) {
  test_support::TempDir dir;
  auto log_of = [&](const std::vector<std::string>& extra,
                    const std::map<std::string, std::string>& env, const std::string& id) {
    std::vector<std::string> args = {"--sim", "--fast", "--duration", "1", "--log-dir",
                                     dir.path(), "--session", id};
    args.insert(args.end(), extra.begin(), extra.end());
    Process p(kDaemon, args, env);
    EXPECT_EQ(p.wait_exit(20s), 0) << p.err();
    std::ifstream in(fs::path(dir.path()) / id / "operator.log");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_NE(log_of({}, {}, "a").find(" info  [core] session a"), std::string::npos);
  EXPECT_EQ(log_of({}, {{"SPDLOG_LEVEL", "warn"}}, "b").find(" info "), std::string::npos);
  const std::string c = log_of({"--log-level", "warn,core=info"}, {}, "c");
  EXPECT_NE(c.find("[core]"), std::string::npos);
  EXPECT_EQ(c.find("[loop]"), std::string::npos);  // loop's info lines are below warn
}

TEST(Daemon, SimulationTalksToEmulatedDevicesOverPtysAndTracksThePerson) {
  // A person placed by the config: the emulated URG-04LX sees them, the driver parses real SCIP
  // frames, the particle filter finds them; the PTU driver brings up the emulated PTU-D46.
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/sim.yaml";
  std::ofstream(cfg) << "session: {log_dir: " << dir.path() << "}\n"
                     << "sim:\n  person: {x_m: 1.6, y_m: 0.4, yaw_deg: 150}\n  homing_s: 0.2\n";
  Process p(kDaemon, {"--sim", "--config", cfg, "--duration", "5", "--session", "dev"});
  ASSERT_EQ(p.wait_exit(30s), 0) << p.err();
  const fs::path folder = fs::path(dir.path()) / "dev";
  const auto events = read_events(folder / "events.jsonl");
  // The virtual participant sits on that seat and turns toward paintings: the track follows
  // their body as the `truth` records have it.
  int bodies = 0, near = 0, ptu = 0;
  const nlohmann::json* truth = nullptr;
  for (const auto& e : events) {
    if (e["type"] == "truth") truth = &e;
    if (e["type"] == "body" && truth != nullptr) {
      ++bodies;
      const auto& tb = (*truth)["body"];
      const double dx = e["x"].get<double>() - tb["x"].get<double>();
      const double dy = e["y"].get<double>() - tb["y"].get<double>();
      double dth = std::fmod(e["theta_deg"].get<double>() - tb["theta_deg"].get<double>() + 540.0,
                             360.0) - 180.0;
      if (std::hypot(dx, dy) < 0.05 && std::abs(dth) < 15.0) ++near;
      EXPECT_NEAR(e["distance"].get<double>(), std::hypot(1.6, 0.4), 0.1);
    }
    if (e["type"] == "ptu") ++ptu;
  }
  EXPECT_GE(bodies, 20);          // 10 scans/s for ~4 s after bring-up
  EXPECT_GE(near, bodies * 9 / 10) << near << " of " << bodies;
  EXPECT_GE(ptu, 3);               // idle feedback at 2 Hz
  // The raw captures are there: the exact bytes the laser sent, the PTU dialogue both ways,
  // ending with the head sent home.
  std::ifstream scip(folder / "laser.scip", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(scip)), std::istreambuf_iterator<char>());
  EXPECT_GT(bytes.size(), 20000u);
  EXPECT_NE(bytes.find("MD0044072500000\n99b\n"), std::string::npos);
  std::ifstream ptu_log(folder / "ptu.log");
  const std::string dialogue((std::istreambuf_iterator<char>(ptu_log)),
                             std::istreambuf_iterator<char>());
  EXPECT_NE(dialogue.find(" pr tr pn px tn tx pl pu tl tu"), std::string::npos);  // queried
  EXPECT_NE(dialogue.find("> pp0 tp0"), std::string::npos) << dialogue.substr(dialogue.size() - 300);
  EXPECT_FALSE(fs::exists(folder / "laser.pty"));  // emulators remove their links on exit
}

// Issue 16: the robot daemon loads a vision model only for a person camera or an FDM, and only
// the ones their detector, landmarks and profile fallback use; session_start and the operator log
// say which. Robot mode (not --sim), no laser or PTU, headless, silent.
struct RobotRun {
  nlohmann::json start;
  std::string models_line;  // the operator log's "vision models: …" line
};
RobotRun run_robot(const std::string& dir, const std::string& name, const std::string& vision_yaml,
                   const std::vector<std::string>& flags) {
  const std::string cfg = dir + "/" + name + ".yaml";
  std::ofstream(cfg) << "session: {log_dir: logs, observe_s: 60}\n"
                     << "loop: {lock_memory: false, realtime_priority: 0}\n"
                     << vision_yaml
                     << "output:\n  eyes: {display: none, record_video: false}\n"
                     << "  speech: {playback: false}\n";
  std::vector<std::string> args = {"--config", cfg, "--laser-port", "none", "--ptu-port", "none",
                                   "--duration", "1", "--session", name};
  args.insert(args.end(), flags.begin(), flags.end());
  Process p(kDaemon, args, {}, dir);
  RobotRun r;
  EXPECT_EQ(p.wait_exit(kRobotRunLimit), 0) << name << ": " << p.err();
  const fs::path folder = fs::path(dir) / "logs" / name;
  const auto events = read_events(folder / "events.jsonl");
  if (!events.empty()) r.start = events.front();
  std::ifstream log(folder / "operator.log");
  for (std::string line; std::getline(log, line);)
    if (const auto at = line.find("vision models: "); at != std::string::npos)
      r.models_line = line.substr(at);
  return r;
}

// A UDP port on loopback that nothing is bound to (just now).
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(Daemon, RobotLoadsOnlyTheVisionModelsItsCamerasUse) {
  test_support::TempDir dir;
  const std::string no_fdm = "vision: {fdm: {device: none}}\n";
  // --camera none, no FDM: no model at all, whatever detector and landmarks say.
  const RobotRun none = run_robot(dir.path(), "none", no_fdm, {"--camera", "none"});
  EXPECT_EQ(none.start["type"], "session_start");
  EXPECT_EQ(none.start["vision_models"], nlohmann::json::array()) << none.start.dump();
  EXPECT_EQ(none.models_line, "vision models: none");
  // UDP head poses from another tracker: no model either.
  const RobotRun udp = run_robot(dir.path(), "udp", no_fdm,
                                 {"--head-udp", std::to_string(free_udp_port())});
  EXPECT_EQ(udp.start["vision_models"], nlohmann::json::array()) << udp.start.dump();
  EXPECT_EQ(udp.models_line, "vision models: none");
  // A person camera (a file that opens; the models load at start-up either way): the
  // defaults' two BlazeFace models (front, and back for the far-face search), dlib 68 and the
  // profile cascade…
  const std::string video = dir.path() + "/person.avi";
  {
    cv::VideoWriter w(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(320, 240));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 10; ++i) w.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 80, 120)));
  }
  const RobotRun cam = run_robot(dir.path(), "cam", no_fdm, {"--camera", video});
  EXPECT_EQ(cam.start["vision_models"],
            (nlohmann::json{"blazeface", "blazeface_back", "dlib68", "profile"}))
      << cam.start.dump();
  EXPECT_EQ(cam.models_line, "vision models: blazeface, blazeface_back, dlib68, profile");
  // …and only the Haar cascade with keypoint landmarks and no profile fallback.
  const RobotRun haar = run_robot(
      dir.path(), "haar",
      "vision: {detector: haar, landmarks: keypoints, profile_fallback: false, "
      "fdm: {device: none}}\n",
      {"--camera", video});
  EXPECT_EQ(haar.start["vision_models"], (nlohmann::json{"haar"})) << haar.start.dump();
  EXPECT_EQ(haar.models_line, "vision models: haar");
}

TEST(Daemon, FastSimulationIsDeterministicForASeed) {
  // Same seed, same flags: the same records apart from ids and wall time.
  auto run = [](const std::string& dir) {
    // Same relative --log-dir from different folders: the effective config (and its sha) match.
    Process p(kDaemon, {"--sim", "--fast", "--duration", "15", "--seed", "4", "--log-dir", "logs",
                        "--session", "d"}, {}, dir);
    EXPECT_EQ(p.wait_exit(30s), 0);
    auto ev = read_events(fs::path(dir) / "logs" / "d" / "events.jsonl");
    for (auto& e : ev) {
      e.erase("wall_time_utc");
      e.erase("period");  // the loop's real measured spread is not simulation output
      e.erase("cost");
      e.erase("cost_mean_ms");
      e.erase("cost_max_ms");
      e.erase("realtime");
      e.erase("memory_locked");
    }
    return ev;
  };
  test_support::TempDir a, b;
  EXPECT_EQ(run(a.path()), run(b.path()));
}

}  // namespace
}  // namespace eyecontact

namespace eyecontact {
namespace {

// Issue 6 end to end: the threaded daemon on the emulated devices runs a ladder with every
// action. The virtual participant is told never to answer, so each rung runs to its wait.
TEST(DaemonBehaviour, LadderDrivesThePtuEmulatorSpeaksAndBlinks) {
  test_support::TempDir dir;
  const std::string methods = dir.path() + "/methods.yaml";
  std::ofstream(methods) << "methods:\n  M4:\n    ladder: [HT, HS, RT, BLINK]\n";
  const std::string cfg = dir.path() + "/sim.yaml";
  std::ofstream(cfg) << "session: {log_dir: " << dir.path() << ", observe_s: 2}\n"
                     << "behaviour: {response_wait_s: 1.0, methods_file: " << methods << "}\n"
                     << "output:\n  eyes: {display: none, record_video: true}\n"
                     << "  speech: {playback: false}\n"
                     << "devices: {ptu: {accel_deg_s2: 2000}}\n"  // as config/sim.yaml
                     << "sim:\n  homing_s: 0.2\n  situation: NPFOV\n"
                     << test_support::never_answering_response();  // every rung runs
  Process p(kDaemon, {"--sim", "--config", cfg, "--duration", "22", "--session", "b"});
  ASSERT_EQ(p.wait_exit(60s), 0) << p.err();
  const fs::path folder = fs::path(dir.path()) / "b";
  const auto events = read_events(folder / "events.jsonl");

  // The ladder in order, with the paper's speeds and amplitude, then AWAY and a failure episode.
  std::vector<std::string> started;
  double hs_start_t = -1.0, hs_centre_deg = 0.0;
  const nlohmann::json* episode = nullptr;
  const nlohmann::json* speech = nullptr;
  for (const auto& e : events) {
    if (e["type"] == "action" && e["phase"] == "start") {
      started.push_back(e["action"].get<std::string>());
      if (e["action"] == "HT") {
        EXPECT_EQ(e["speed_deg_s"], 120);
      }
      if (e["action"] == "HS") {
        EXPECT_EQ(e["amplitude_deg"], 30);
        EXPECT_EQ(e["speed_deg_s"], 240);
        hs_start_t = e["t"].get<double>();
        hs_centre_deg = e["pan_deg"].get<double>();
      }
      if (e["action"] == "RT") {
        EXPECT_EQ(e["text"], "excuse me");
      }
    }
    if (e["type"] == "episode") episode = &e;
    if (e["type"] == "speech") speech = &e;
  }
  EXPECT_EQ(started, (std::vector<std::string>{"HT", "HS", "RT", "BLINK", "AWAY"}));
  ASSERT_NE(episode, nullptr);
  EXPECT_EQ((*episode)["outcome"], "failure");
  EXPECT_EQ((*episode)["situation"], "NPFOV");  // the scripted painting group

  // The head really went there: measured PTU positions during the shake reach centre ± 30°.
  double lo = 1e9, hi = -1e9;
  for (const auto& e : events) {
    if (e["type"] != "ptu") continue;
    const double t = e["t"].get<double>();
    if (t < hs_start_t || t > hs_start_t + 2.5) continue;
    lo = std::min(lo, e["pan_deg"].get<double>());
    hi = std::max(hi, e["pan_deg"].get<double>());
  }
  EXPECT_NEAR(hi, hs_centre_deg + 30.0, 1.0);
  EXPECT_NEAR(lo, hs_centre_deg - 30.0, 1.0);
  // What the PTU feedback measured, in each head action's end record: HT at 120°/s ± 10 %, the
  // shake's 60° swing at ≥ 220°/s (the simulated lab's unit is a full-step PTU-D46-17 at
  // 2000°/s², configured like the paper's head).
  int measured = 0;
  for (const auto& e : events) {
    if (e["type"] != "action" || e["phase"] != "end") continue;
    if (e["action"] == "HT") {
      EXPECT_NEAR(e["peak_speed_deg_s"].get<double>(), 120.0, 12.0) << e.dump();
      ++measured;
    }
    if (e["action"] == "HS") {
      EXPECT_GE(e["peak_speed_deg_s"].get<double>(), 220.0) << e.dump();
      EXPECT_NEAR(e["swing_deg"].get<double>(), 60.0, 5.0) << e.dump();
      EXPECT_GT(e["feedback_samples"].get<int>(), 10) << e.dump();
      ++measured;
    }
  }
  EXPECT_EQ(measured, 2);

  // ... and the PTU-D46 bytes, in the positions of the resolution the unit reported
  // (session_start.ptu): HT at 120°/s, the shake's three waypoints in order (±30° around the
  // centre), home at the end.
  ASSERT_TRUE(events.front()["ptu"].is_object()) << events.front().dump();
  const double arcsec = events.front()["ptu"]["pan_resolution_arcsec"].get<double>();
  EXPECT_NEAR(arcsec, 370.2857, 0.001);  // full step
  std::ifstream ptu_log(folder / "ptu.log");
  const std::string dialogue((std::istreambuf_iterator<char>(ptu_log)),
                             std::istreambuf_iterator<char>());
  const long ht_pos_s = std::lround(120.0 * 3600.0 / arcsec);
  EXPECT_NE(dialogue.find("> ps" + std::to_string(ht_pos_s) + " ts" + std::to_string(ht_pos_s) +
                          " pp"),
            std::string::npos);
  const long centre = std::lround(hs_centre_deg * 3600.0 / arcsec);
  const long amp = std::lround(30.0 * 3600.0 / arcsec);
  const auto a = dialogue.find("pp" + std::to_string(centre + amp));
  const auto b = dialogue.find("pp" + std::to_string(centre - amp), a);
  const auto c = dialogue.find("pp" + std::to_string(centre) + " ", b);
  EXPECT_NE(a, std::string::npos) << dialogue.substr(0, 2000);
  EXPECT_NE(b, std::string::npos);
  EXPECT_NE(c, std::string::npos);

  // The reference term as real espeak-ng audio: a RIFF/WAVE of plausible length, not silent.
  ASSERT_NE(speech, nullptr);
  EXPECT_EQ((*speech)["wav"], "speech-001.wav");
  EXPECT_GT((*speech)["duration_s"].get<double>(), 0.4);
  EXPECT_LT((*speech)["duration_s"].get<double>(), 2.0);
  std::ifstream wav(folder / "speech-001.wav", std::ios::binary);
  const std::string audio((std::istreambuf_iterator<char>(wav)), std::istreambuf_iterator<char>());
  ASSERT_GT(audio.size(), 44u + 8000u);
  EXPECT_EQ(audio.substr(0, 4), "RIFF");
  EXPECT_EQ(audio.substr(8, 4), "WAVE");
  double sum2 = 0.0;
  const std::size_t samples = (audio.size() - 44) / 2;
  for (std::size_t i = 0; i < samples; ++i) {
    const auto lo8 = static_cast<unsigned char>(audio[44 + 2 * i]);
    const auto hi8 = static_cast<signed char>(audio[45 + 2 * i]);
    const double v = static_cast<double>(hi8 * 256 + lo8);
    sum2 += v * v;
  }
  EXPECT_GT(std::sqrt(sum2 / static_cast<double>(samples)), 300.0);  // not silence

  // The BLINK in the recorded eyes: frames whose eyelids are partly or fully closed differ from
  // the open eyes; about 3 blinks × 3 frames of the paper's partial/closed/partial sequence.
  cv::VideoCapture video((folder / "eyes.avi").string());
  ASSERT_TRUE(video.isOpened());
  // The visible sclera (near-white) shrinks as the lids come down; the irises moving with the
  // gaze change it only a little.
  cv::Mat frame, gray;
  std::vector<int> sclera;
  while (video.read(frame)) {
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    sclera.push_back(cv::countNonZero(gray > 225));
  }
  const int frames = static_cast<int>(sclera.size());
  const int open_px = sclera.empty() ? 0 : *std::max_element(sclera.begin(), sclera.end());
  int lidded = 0;
  for (const int px : sclera) lidded += px < open_px * 7 / 10 ? 1 : 0;
  EXPECT_GT(frames, 20 * 25);  // ~30 fps over the session
  EXPECT_GE(lidded, 6) << frames << " frames";
  EXPECT_LE(lidded, 40);
}

}  // namespace
}  // namespace eyecontact
