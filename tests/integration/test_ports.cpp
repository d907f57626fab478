// One owner per serial port (issue 16), with the real binaries on real pseudo-terminals: a second
// eyecontactd or an `eyecontact probe` on a port a daemon uses is refused and named, and the daemon
// runs on untouched; a port that another process holds when a driver reconnects is a `busy`
// fault that clears once the holder lets go; an emulator owns its link path while it runs and
// removes it when it stops.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "test_support/events.hpp"
#include "test_support/process.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;
using test_support::Process;
using test_support::read_events;
using test_support::records_so_far;
using test_support::wait_for_record;

const std::string kDaemon = EYECONTACTD_PATH;
const std::string kEyecontact = EYECONTACT_PATH;
constexpr int kExitCantCreate = 73;  // eyecontactd: the devices cannot be set up

bool wait_for_symlink(const std::string& path, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::is_symlink(path)) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

bool link_exists(const std::string& path) { return fs::exists(fs::symlink_status(path)); }

// The robot's daemon without cameras, audio or a window: only the laser and the PTU.
std::string robot_config(const std::string& dir) {
  const std::string cfg = dir + "/robot.yaml";
  std::ofstream(cfg) << "session: {log_dir: logs, observe_s: 2}\n"
                     << "vision: {fdm: {device: none}}\n"
                     << "output:\n  eyes: {display: none}\n  speech: {playback: false}\n";
  return cfg;
}

std::vector<std::string> daemon_args(const std::string& cfg, const std::string& laser,
                                     const std::string& ptu, const std::string& session,
                                     int duration_s) {
  return {"--config", cfg,    "--laser-port", laser, "--ptu-port", ptu, "--camera", "none",
          "--duration", std::to_string(duration_s), "--session", session};
}

std::vector<json> of_type(const std::vector<json>& ev, const std::string& type) {
  std::vector<json> out;
  for (const auto& e : ev)
    if (e["type"] == type) out.push_back(e);
  return out;
}

double last_t(const fs::path& events) {
  double t = 0.0;
  for (const auto& e : records_so_far(events)) t = std::max(t, e["t"].get<double>());
  return t;
}

// An emulated URG-04LX (a person straight ahead, so the daemon's tracker has a body to record)
// and an emulated PTU-D46, each its own process, as on a bench without the robot.
struct Bench {
  test_support::TempDir dir;
  std::string laser = dir.path() + "/laser";
  std::string ptu = dir.path() + "/ptu";
  std::string cfg = robot_config(dir.path());
  Process urg{kEyecontact, {"emulate", "urg", "--link", laser, "--ellipse", "1.5,0,90,0.25,0.15"}};
  Process pan_tilt{kEyecontact, {"emulate", "ptu", "--link", ptu}};

  fs::path events(const std::string& session) const {
    return fs::path(dir.path()) / "logs" / session / "events.jsonl";
  }
  bool ready() { return wait_for_symlink(laser, 60s) && wait_for_symlink(ptu, 60s); }
};

// The daemon holds its ports from start-up: once the PTU reports, both are taken.
bool wait_until_running(const fs::path& events) {
  return wait_for_record(events, 60s, [](const json& e) { return e["type"] == "ptu"; })
      .has_value();
}

// A running daemon went on untouched: the laser and the PTU still deliver after `t_refused`
// (when the intruders had been turned away); then SIGTERM ends its session (exit 0) and the
// record shows no fault. The session is long (kOwnerSession_s) and ended by the signal, so a
// slow machine (the sanitizer builds) cannot end it before the intruders are done.
void expect_ran_on_untouched(Process& daemon, const fs::path& events, double t_refused) {
  const auto after = [&](const char* type) {
    return wait_for_record(events, 30s, [&](const json& e) {
             return e["type"] == type && e["t"].get<double>() > t_refused;
           }).has_value();
  };
  EXPECT_TRUE(after("ptu")) << "no PTU feedback after the refusals";
  EXPECT_TRUE(after("body")) << "no laser (body) records after the refusals";
  daemon.signal(SIGTERM);
  ASSERT_EQ(daemon.wait_exit(60s), 0) << daemon.err();
  const auto ev = read_events(events);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.back()["type"], "session_end");
  EXPECT_EQ(ev.back()["faults"], 0) << ev.back();
  EXPECT_TRUE(of_type(ev, "fault").empty()) << of_type(ev, "fault").front();
}

constexpr int kOwnerSession_s = 300;  // ended by SIGTERM once the test has seen what it needs

TEST(Ports, ASecondDaemonOnTheSamePortsRefusesToStartAndTheFirstRunsOn) {
  Bench b;
  ASSERT_TRUE(b.ready());
  Process first(kDaemon, daemon_args(b.cfg, b.laser, b.ptu, "first", kOwnerSession_s), {},
                b.dir.path());
  ASSERT_TRUE(wait_until_running(b.events("first"))) << first.err();
  const std::string holder = "PID " + std::to_string(first.pid());

  // Both ports: the laser's is named (taken first).
  Process second(kDaemon, daemon_args(b.cfg, b.laser, b.ptu, "second", 8), {}, b.dir.path());
  ASSERT_EQ(second.wait_exit(30s), kExitCantCreate) << second.err();
  EXPECT_NE(second.err().find("laser port " + b.laser + " is busy"), std::string::npos)
      << second.err();
  EXPECT_NE(second.err().find(holder), std::string::npos) << second.err();
  // The PTU's port alone: named too.
  Process third(kDaemon, daemon_args(b.cfg, "none", b.ptu, "third", 8), {}, b.dir.path());
  ASSERT_EQ(third.wait_exit(30s), kExitCantCreate) << third.err();
  EXPECT_NE(third.err().find("PTU port " + b.ptu + " is busy"), std::string::npos) << third.err();
  EXPECT_NE(third.err().find(holder), std::string::npos) << third.err();
  // The refused daemons never got as far as a loop.
  for (const char* s : {"second", "third"})
    for (const auto& e : read_events(b.events(s))) EXPECT_EQ(e["type"], "session_start") << s;

  expect_ran_on_untouched(first, b.events("first"), last_t(b.events("first")));
}

TEST(Ports, AProbeOnADaemonsPortRefusesAndTheDaemonRunsOn) {
  Bench b;
  ASSERT_TRUE(b.ready());
  Process daemon(kDaemon, daemon_args(b.cfg, b.laser, b.ptu, "probed", kOwnerSession_s), {},
                 b.dir.path());
  ASSERT_TRUE(wait_until_running(b.events("probed"))) << daemon.err();
  const std::string holder = "PID " + std::to_string(daemon.pid()) + " (eyecontactd)";

  Process laser(kEyecontact, {"probe", "laser", "--port", b.laser, "--scans", "3"});
  ASSERT_EQ(laser.wait_exit(30s), 1) << laser.err();
  EXPECT_NE(laser.err().find(b.laser + " is busy"), std::string::npos) << laser.err();
  EXPECT_NE(laser.err().find(holder), std::string::npos) << laser.err();
  EXPECT_EQ(laser.out().find("scan"), std::string::npos) << "the probe printed scans: "
                                                          << laser.out();
  Process ptu(kEyecontact, {"probe", "ptu", "--port", b.ptu, "--json"});
  ASSERT_EQ(ptu.wait_exit(30s), 1) << ptu.err();
  EXPECT_NE(ptu.err().find(b.ptu + " is busy"), std::string::npos) << ptu.err();
  EXPECT_NE(ptu.err().find(holder), std::string::npos) << ptu.err();
  json j = json::parse(ptu.out(), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << ptu.out();
  EXPECT_NE(j["error"].get<std::string>().find("busy"), std::string::npos) << j;

  expect_ran_on_untouched(daemon, b.events("probed"), last_t(b.events("probed")));
}

TEST(Ports, ABusyPortOnReconnectIsAFaultAndRecoversOnceTheHolderLetsGo) {
  // The daemon's laser port is a link of our own, first to one emulator; that emulator goes away
  // (the driver reconnects) while the link already leads to a second emulator's pty — which
  // this test holds locked, as another program would. The reconnect finds the port busy.
  test_support::TempDir dir;
  const std::string one = dir.path() + "/urg-one", two = dir.path() + "/urg-two";
  const std::string port = dir.path() + "/laser";
  const std::string person = "1.5,0,90,0.25,0.15";
  auto first = std::make_unique<Process>(
      kEyecontact, std::vector<std::string>{"emulate", "urg", "--link", one, "--ellipse", person});
  Process second(kEyecontact, {"emulate", "urg", "--link", two, "--ellipse", person});
  // The PTU's feedback records are the session's clock while the laser is out.
  const std::string ptu = dir.path() + "/ptu";
  Process pan_tilt(kEyecontact, {"emulate", "ptu", "--link", ptu});
  ASSERT_TRUE(wait_for_symlink(one, 60s) && wait_for_symlink(two, 60s) &&
              wait_for_symlink(ptu, 60s));
  fs::create_symlink(fs::read_symlink(one), port);
  Process daemon(kDaemon,
                 daemon_args(robot_config(dir.path()), port, ptu, "busy", 60), {}, dir.path());
  const fs::path events = fs::path(dir.path()) / "logs" / "busy" / "events.jsonl";
  ASSERT_TRUE(wait_for_record(events, 60s, [](const json& e) { return e["type"] == "body"; }))
      << "the laser never delivered: " << daemon.err();

  const fs::path pty_two = fs::read_symlink(two);
  const int held = ::open(pty_two.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  const fs::path tmp = dir.path() + "/laser.new";
  fs::create_symlink(pty_two, tmp);
  fs::rename(tmp, port);  // atomically: the port now leads to the held pty
  first->signal(SIGTERM);
  ASSERT_EQ(first->wait_exit(30s), 0);
  first.reset();

  const auto is_fault = [](const json& e, const char* what, bool recovered) {
    return e["type"] == "fault" && e["device"] == "laser" && e["what"] == what &&
           e["recovered"] == recovered;
  };
  const auto busy = wait_for_record(events, 30s, [&](const json& e) {
    return is_fault(e, "busy", false);
  });
  ASSERT_TRUE(busy) << "no busy fault while the port is held";
  // Still busy while held: the driver retries with its backoff (at most 2 s apart), and never
  // gets through — no recovery while we hold the lock.
  const double t_busy = busy->at("t");
  ASSERT_TRUE(wait_for_record(events, 30s, [&](const json& e) {
    return e["type"] == "ptu" && e["t"].get<double>() > t_busy + 3.0;
  })) << "the session stopped while the laser was out";
  for (const auto& e : records_so_far(events))
    EXPECT_FALSE(e["type"] == "fault" && e["recovered"] == true) << e;

  ::close(held);  // the holder lets go
  const auto released_at = std::chrono::steady_clock::now();
  const auto back = wait_for_record(events, 30s, [&](const json& e) {
    return is_fault(e, "busy", true);
  });
  ASSERT_TRUE(back) << "no recovery after the holder let go";
  std::cout << "busy for " << back->at("down_s") << " s; recovery on record "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - released_at).count()
            << " s after the holder let go\n";
  EXPECT_NEAR(back->at("down_s").get<double>(), back->at("t").get<double>() - t_busy, 0.005);
  ASSERT_TRUE(wait_for_record(events, 30s, [&](const json& e) {
    return e["type"] == "body" && e["t"].get<double>() > back->at("t").get<double>();
  })) << "no laser data after the recovery";
  daemon.signal(SIGTERM);
  ASSERT_EQ(daemon.wait_exit(30s), 0) << daemon.err();

  const auto faults = of_type(read_events(events), "fault");
  // The outage: the emulator went (unplugged or an I/O error), then the port was busy; each
  // fault has its recovery.
  ASSERT_EQ(faults.size(), 4u) << json(faults);
  EXPECT_EQ(faults[0]["recovered"], false);
  EXPECT_NE(faults[0]["what"], "busy");
  EXPECT_TRUE(is_fault(faults[1], "busy", false));
  EXPECT_EQ(faults[2]["what"], faults[0]["what"]);
  EXPECT_EQ(faults[2]["recovered"], true);
  EXPECT_TRUE(is_fault(faults[3], "busy", true));
  EXPECT_EQ(read_events(events).back()["faults"], 2);
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait_exit(30s), 0);
  pan_tilt.signal(SIGTERM);
  EXPECT_EQ(pan_tilt.wait_exit(30s), 0);
}

// ----- the emulators' links ---------------------------------------------------------------

TEST(EmulatorLinks, ALiveEmulatorsLinkIsRefusedAndLeftAlone) {
  test_support::TempDir dir;
  const std::string link = dir.path() + "/ptu";
  Process owner(kEyecontact, {"emulate", "ptu", "--link", link});
  ASSERT_TRUE(wait_for_symlink(link, 60s));
  const fs::path pty = fs::read_symlink(link);
  const std::string holder = "PID " + std::to_string(owner.pid());
  for (const char* kind : {"ptu", "urg"}) {
    Process intruder(kEyecontact, {"emulate", kind, "--link", link});
    EXPECT_EQ(intruder.wait_exit(30s), 1) << kind;
    EXPECT_NE(intruder.err().find(link + " belongs to a running emulator"), std::string::npos)
        << kind << ": " << intruder.err();
    EXPECT_NE(intruder.err().find(holder), std::string::npos) << kind << ": " << intruder.err();
    EXPECT_EQ(fs::read_symlink(link), pty) << kind << " replaced the live link";
  }
  // The owner still answers through its link.
  Process probe(kEyecontact, {"probe", "ptu", "--port", link, "--json"});
  EXPECT_EQ(probe.wait_exit(30s), 0) << probe.err();
  owner.signal(SIGTERM);
  EXPECT_EQ(owner.wait_exit(30s), 0);
  EXPECT_FALSE(link_exists(link));
  EXPECT_FALSE(link_exists(link + ".lock"));
}

TEST(EmulatorLinks, ACrashedEmulatorsStaleLinkIsReplaced) {
  test_support::TempDir dir;
  const std::string link = dir.path() + "/laser";
  {
    Process crashed(kEyecontact, {"emulate", "urg", "--link", link});
    ASSERT_TRUE(wait_for_symlink(link, 60s));
    crashed.signal(SIGKILL);
    ASSERT_EQ(crashed.wait_exit(30s), 128 + SIGKILL);
  }
  ASSERT_TRUE(fs::is_symlink(link)) << "a killed emulator cannot clean up";
  ASSERT_TRUE(link_exists(link + ".lock"));
  Process next(kEyecontact, {"emulate", "urg", "--link", link});
  // The new owner writes its PID into the lock file, then replaces the link.
  const std::string mine = std::to_string(next.pid()) + "\n";
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline && test_support::slurp(link + ".lock") != mine)
    std::this_thread::sleep_for(10ms);
  ASSERT_EQ(test_support::slurp(link + ".lock"), mine) << "the stale lock file was not taken";
  // Its pty behind the link, answering there.
  Process probe(kEyecontact, {"probe", "laser", "--port", link, "--scans", "1"});
  EXPECT_EQ(probe.wait_exit(30s), 0) << probe.err();
  const std::string pty = fs::read_symlink(link).string();
  next.signal(SIGINT);
  ASSERT_EQ(next.wait_exit(30s), 0) << next.err();
  EXPECT_NE(next.out().find(link + " -> " + pty), std::string::npos) << next.out();
  EXPECT_FALSE(link_exists(link));
  EXPECT_FALSE(link_exists(link + ".lock"));
}

TEST(EmulatorLinks, EachStopSignalRemovesTheLink) {
  test_support::TempDir dir;
  for (const char* kind : {"urg", "ptu"}) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      const std::string link = dir.path() + "/" + kind + std::to_string(sig);
      Process emu(kEyecontact, {"emulate", kind, "--link", link});
      ASSERT_TRUE(wait_for_symlink(link, 60s)) << kind;
      ASSERT_TRUE(link_exists(link + ".lock")) << kind;
      emu.signal(sig);
      EXPECT_EQ(emu.wait_exit(30s), 0) << kind << " signal " << sig << ": " << emu.err();
      EXPECT_FALSE(link_exists(link)) << kind << " signal " << sig;
      EXPECT_FALSE(link_exists(link + ".lock")) << kind << " signal " << sig;
    }
  }
}

}  // namespace
}  // namespace eyecontact
