// Fault handling end to end (issue 9): the real eyecontactd in real-time simulation, its drivers
// talking SCIP 2.0 and PTU-D46 over pseudo-terminals to the emulators, which carry out planned
// faults (--sim-fault): the device node vanishes and comes back, the device goes silent, the
// line carries garbage. Each fault must become `fault` records with the right `what`, the
// daemon keeps ticking, the FSM and the head hold still while the device is out and carry on
// when it is back (the ladder's waits do not count the held time), the PTU is halted, and no
// record is lost.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "test_support/events.hpp"
#include "test_support/mjpeg_server.hpp"
#include "test_support/process.hpp"
#include "test_support/sim_config.hpp"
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

#ifdef EYECONTACT_SLOW_BUILD
constexpr double kSlack = 2.0;  // sanitized drivers and models run slower
#else
constexpr double kSlack = 1.0;
#endif

// A participant who never answers (so the ladder runs through the faults), a short
// observation, no audio or window.
std::string write_config(const std::string& dir) {
  const std::string cfg = dir + "/faults.yaml";
  std::ofstream out(cfg);
  out << "session: {log_dir: logs, observe_s: 3}\n"
      << "output:\n  eyes: {display: none}\n  speech: {playback: false}\n"
      << "sim:\n  homing_s: 0.2\n  situation: OFOV\n" << test_support::never_answering_response();
  return cfg;
}

struct Session {
  std::shared_ptr<test_support::TempDir> dir;  // kept while the folder is inspected
  std::vector<json> ev;
  fs::path folder;
};

Session run(const std::string& id, double duration_s, const std::vector<std::string>& faults) {
  auto dir = std::make_shared<test_support::TempDir>();
  const std::string cfg = write_config(dir->path());
  std::vector<std::string> args = {"--config", cfg, "--sim", "--condition", "M4", "--seed", "5",
                                   "--session", id, "--duration", std::to_string(duration_s)};
  for (const auto& f : faults) {
    args.push_back("--sim-fault");
    args.push_back(f);
  }
  Process p(kDaemon, args, {}, dir->path());
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(static_cast<int>(duration_s * 3 + 60))), 0)
      << p.err();
  Session s;
  s.dir = dir;
  s.folder = fs::path(dir->path()) / "logs" / id;
  s.ev = read_events(s.folder / "events.jsonl");
  return s;
}

// The lines of the session's operator.log that contain `what` (for failure messages).
std::string log_lines(const Session& s, const std::string& what) {
  std::ifstream in(s.folder / "operator.log");
  std::string line, out;
  while (std::getline(in, line))
    if (line.find(what) != std::string::npos) out += line + "\n";
  return out;
}

std::vector<json> of_type(const Session& s, const std::string& type) {
  std::vector<json> out;
  for (const auto& e : s.ev)
    if (e["type"] == type) out.push_back(e);
  return out;
}

// The first record of `type` at or after t matching `pred`.
template <class Pred>
std::optional<json> first_after(const Session& s, const std::string& type, double t, Pred pred) {
  for (const auto& e : s.ev)
    if (e["type"] == type && e["t"].get<double>() >= t && pred(e)) return e;
  return std::nullopt;
}

double sim_fault_time(const Session& s, const std::string& device, const std::string& kind,
                      const std::string& phase) {
  for (const auto& e : of_type(s, "sim_fault"))
    if (e["device"] == device && e["kind"] == kind && e["phase"] == phase) return e["t"];
  ADD_FAILURE() << "no sim_fault " << device << " " << kind << " " << phase;
  return 1e9;
}

// The loop kept ticking through every fault. Its deadlines run at 30 Hz from its first tick (the
// FSM's first `state` record) to its last (session_end's t); TickLoop either ticks at a deadline
// or, after an overrun, skips it and counts it in missed_ticks (it never bursts), so ticks plus
// missed ticks follow from those two times — a deadline lost without a trace fails here. The
// share of deadlines missed is what the machine did to the loop: a fault must not stall it (a
// driver blocking the loop for one 2 s backoff alone would miss 60 ticks, 6 % of a 34 s
// session), and what a busy machine does to the normally scheduled loop (the tests do not ask
// for SCHED_FIFO) is a few delayed wake-ups: measured with the whole suite running in parallel
// on two loaded cores, at most a few ticks per thousand. Under the sanitizers the loop's own
// work is several times slower.
void expect_loop_kept_its_period(const Session& s) {
  const json& end = s.ev.back();
  const auto first = first_after(s, "state", 0.0, [](const json&) { return true; });
  ASSERT_TRUE(first) << "no state record: the loop never ticked";
  const double ticks = end["ticks"].get<double>();
  const double missed = end["missed_ticks"].get<double>();
  const double deadlines = (end["t"].get<double>() - first->at("t").get<double>()) * 30.0 + 1.0;
  EXPECT_NEAR(ticks + missed, deadlines, 2.0)
      << ticks << " ticks + " << missed << " missed, " << deadlines << " deadlines";
  EXPECT_LE(missed, deadlines * (kSlack > 1.0 ? 0.10 : 0.02))
      << "overruns " << end["overruns"] << ", longest period " << end["period"]["max_ms"] << " ms";
}

// Nothing lost, the loop kept its period, the record ends properly.
// `min_faults`: the faults the plan must at least give (a stop, or a garbage report, each).
void expect_whole_record(const Session& s, std::uint64_t min_faults) {
  ASSERT_FALSE(s.ev.empty());
  const json& end = s.ev.back();
  ASSERT_EQ(end["type"], "session_end");
  EXPECT_EQ(end["reason"], "duration");
  EXPECT_EQ(end["records_lost"], 0);
  EXPECT_GE(end["faults"].get<std::uint64_t>(), min_faults);
  std::uint64_t faults = 0;  // a device stopping, and each garbage report; not the recoveries
  for (const auto& f : of_type(s, "fault"))
    if (f["recovered"] == false || f["what"] == "garbage") ++faults;
  EXPECT_EQ(end["faults"].get<std::uint64_t>(), faults);
  for (const auto& ls : of_type(s, "loop_stats")) EXPECT_EQ(ls["records_lost"], 0);
  expect_loop_kept_its_period(s);
}

// The record of a fault and its recovery for `device`: (start, recovered) records after t.
struct FaultSpan {
  json down, up;
};
std::optional<FaultSpan> fault_span(const Session& s, const std::string& device, double after,
                                    const std::string& what) {
  const auto down = first_after(s, "fault", after, [&](const json& e) {
    return e["device"] == device && e["what"] == what && e["recovered"] == false;
  });
  if (!down) return std::nullopt;
  const auto up = first_after(s, "fault", down->at("t").get<double>(), [&](const json& e) {
    return e["device"] == device && e["what"] == what && e["recovered"] == true;
  });
  if (!up) return std::nullopt;
  return FaultSpan{*down, *up};
}

// While held, the FSM starts no action; the holds in the record bracket each fault.
struct Hold {
  double start = 0, end = 0;
};
std::vector<Hold> holds(const Session& s) {
  std::vector<Hold> out;
  for (const auto& e : of_type(s, "hold")) {
    if (e["phase"] == "start") out.push_back({e["t"].get<double>(), 1e9});
    if (e["phase"] == "end" && !out.empty()) out.back().end = e["t"].get<double>();
  }
  return out;
}

void expect_no_action_starts_while_held(const Session& s) {
  for (const Hold& h : holds(s)) {
    for (const auto& a : of_type(s, "action")) {
      const double t = a["t"];
      if (a["phase"] == "start" && a["action"] != "BLINK") {
        EXPECT_FALSE(t > h.start && t < h.end)
            << a.dump() << " started during the hold " << h.start << "–" << h.end;
      }
    }
  }
}

// The head stands still while held: measured pan within 0.5° (after 0.4 s to stop).
void expect_head_still_while_held(const Session& s) {
  for (const Hold& h : holds(s)) {
    double lo = 1e9, hi = -1e9;
    int n = 0;
    for (const auto& p : of_type(s, "ptu")) {
      const double t = p["t"];
      if (t < h.start + 0.4 || t > h.end) continue;
      lo = std::min(lo, p["pan_deg"].get<double>());
      hi = std::max(hi, p["pan_deg"].get<double>());
      ++n;
    }
    if (n >= 2) {
      EXPECT_LT(hi - lo, 0.5) << "the head moved during the hold " << h.start << "–" << h.end;
    }
  }
}

// The ladder ran to its end (failure: nobody answers) in the right order, so the FSM resumed
// after every hold.
void expect_ladder_completed(const Session& s) {
  const auto ep = of_type(s, "episode");
  ASSERT_EQ(ep.size(), 1u);
  EXPECT_EQ(ep[0]["outcome"], "failure");
  EXPECT_EQ(ep[0]["actions"], json::parse(R"(["HT","HS","RT"])"));
}

TEST(Faults, PulledLaserCableSilenceAndGarbageAreRecordedHeldAndSurvived) {
  // Observation ends at 3 s; HT, 4 s wait, HS, 4 s wait, RT, 4 s wait: the faults fall into the
  // ladder.
  const Session s = run("laser", 34, {"laser:unplug@6+2", "laser:silence@15+2", "laser:garbage@24+1"});
  expect_whole_record(s, 3);

  // Unplug: noticed at once (end of file on the line), back within 3 s of the replug (the
  // USB-powered sensor reboots: SCIP 1.1 probe, PP/VV/II, TM, MD).
  const double unplug = sim_fault_time(s, "laser", "unplug", "start");
  const double replug = sim_fault_time(s, "laser", "unplug", "end");
  const auto u = fault_span(s, "laser", unplug, "unplugged");
  ASSERT_TRUE(u) << "no unplugged fault/recovery pair";
  EXPECT_LT(u->down["t"].get<double>() - unplug, 0.5 * kSlack);
  EXPECT_LT(u->up["t"].get<double>() - replug, 3.0 * kSlack);
  EXPECT_GT(u->up["t"].get<double>(), replug);
  EXPECT_NEAR(u->up["down_s"].get<double>(), u->up["t"].get<double>() - u->down["t"].get<double>(), 0.01);
  std::cout << "laser unplug: noticed after " << u->down["t"].get<double>() - unplug
            << " s, streaming " << u->up["t"].get<double>() - replug << " s after the replug\n";

  // Silence: noticed after the driver's silence timeout (10 scan periods = 1 s), back within
  // 3 s of the sensor speaking again.
  const double quiet = sim_fault_time(s, "laser", "silence", "start");
  const double speaks = sim_fault_time(s, "laser", "silence", "end");
  const auto q = fault_span(s, "laser", quiet, "silent");
  ASSERT_TRUE(q) << "no silent fault/recovery pair";
  EXPECT_GT(q->down["t"].get<double>() - quiet, 0.9);
  EXPECT_LT(q->down["t"].get<double>() - quiet, 1.6 * kSlack);
  EXPECT_LT(q->up["t"].get<double>() - speaks, 3.0 * kSlack);
  std::cout << "laser silence: noticed after " << q->down["t"].get<double>() - quiet
            << " s, streaming " << q->up["t"].get<double>() - speaks << " s after it spoke\n";

  // Garbage: counted, recorded (recovered: the driver resynchronised), the laser kept streaming.
  const double noise = sim_fault_time(s, "laser", "garbage", "start");
  const auto g = first_after(s, "fault", noise, [](const json& e) {
    return e["device"] == "laser" && e["what"] == "garbage";
  });
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->at("recovered").get<bool>());
  EXPECT_GE(g->at("count").get<int>(), 1);
  EXPECT_LT(g->at("t").get<double>() - noise, 1.0 * kSlack);
  int scans_in_noise = 0;
  for (const auto& b : of_type(s, "body"))
    if (b["t"] > noise && b["t"] < noise + 1.0) ++scans_in_noise;
  EXPECT_GT(scans_in_noise, 0) << "the good scans between the garbage should still arrive";

  // Bodies again after each recovery: the tracker resumed.
  for (double t : {u->up["t"].get<double>(), q->up["t"].get<double>()})
    EXPECT_TRUE(first_after(s, "body", t, [&](const json& e) { return e["t"] < t + 1.0; }))
        << "no body within 1 s of the recovery at " << t;

  // The FSM held: a hold brackets each fault, no action started while held, the head stood
  // still, and the ladder resumed to its end.
  const auto hs = holds(s);
  ASSERT_GE(hs.size(), 3u);
  // The hold that brackets the unplug. A start-up on a loaded machine (sanitizers, a build
  // beside) may hold once before the first planned fault; say what it was, for the log.
  const double down = u->down["t"].get<double>();
  const auto bracket =
      std::find_if(hs.begin(), hs.end(), [&](const Hold& h) { return h.end >= down; });
  ASSERT_NE(bracket, hs.end()) << "no hold at or after the unplug at " << down;
  for (auto h = hs.begin(); h != bracket; ++h) {
    std::cout << "a hold before the first planned fault: " << h->start << "–" << h->end
              << " s; its faults:\n";
    for (const auto& f : of_type(s, "fault"))
      if (f["t"].get<double>() <= h->end) std::cout << "  " << f.dump() << "\n";
  }
  EXPECT_LE(bracket->start, down + 1e-6);
  EXPECT_GE(bracket->end, u->up["t"].get<double>() + 0.45);  // fault_settle_s 0.5
  expect_no_action_starts_while_held(s);
  expect_head_still_while_held(s);
  expect_ladder_completed(s);
}

TEST(Faults, PtuUnplugSilenceAndGarbageHaltTheHeadAndTheLadderWaits) {
  const Session s = run("ptu", 34, {"ptu:unplug@5+2", "ptu:silence@14+2", "ptu:garbage@23+1"});
  expect_whole_record(s, 3);

  const double unplug = sim_fault_time(s, "ptu", "unplug", "start");
  const double replug = sim_fault_time(s, "ptu", "unplug", "end");
  const auto u = fault_span(s, "ptu", unplug, "unplugged");
  ASSERT_TRUE(u) << "no unplugged fault/recovery pair";
  EXPECT_LT(u->down["t"].get<double>() - unplug, 0.8 * kSlack);
  EXPECT_GT(u->up["t"].get<double>(), replug);
  // The worst case follows from the driver's reconnect logic (PtuDriverOptions): after the loss
  // it retries with a doubling backoff capped at reconnect_backoff_max (2 s), so the first
  // attempt after the replug comes at most 2 s after it; that bring-up (the wake and its 0.1 s of
  // quiet, then a handful of short exchanges at 9600 baud) takes a few tenths of a second. On a loaded machine that first
  // bring-up can fail (a reply later than reply_timeout): the backoff doubles to its cap again and
  // the next attempt comes 2 s later. Two capped backoffs plus a bring-up allowance of 1 s.
  const double ptu_reconnect_bound_s = 2 * 2.0 + 1.0 * kSlack;
  EXPECT_LT(u->up["t"].get<double>() - replug, ptu_reconnect_bound_s)
      << "the [ptu] lines of operator.log:\n" << log_lines(s, "[ptu]");
  std::cout << "ptu unplug: noticed after " << u->down["t"].get<double>() - unplug
            << " s, up " << u->up["t"].get<double>() - replug << " s after the replug\n";

  // Silence: three reply timeouts in a row (3 × 250 ms, plus the exchange in progress).
  const double quiet = sim_fault_time(s, "ptu", "silence", "start");
  const double speaks = sim_fault_time(s, "ptu", "silence", "end");
  const auto q = fault_span(s, "ptu", quiet, "silent");
  ASSERT_TRUE(q) << "no silent fault/recovery pair";
  EXPECT_LT(q->down["t"].get<double>() - quiet, 2.5 * kSlack);
  EXPECT_LT(q->up["t"].get<double>() - speaks, 3.0 * kSlack);
  std::cout << "ptu silence: noticed after " << q->down["t"].get<double>() - quiet
            << " s, up " << q->up["t"].get<double>() - speaks << " s after it spoke\n";

  const double noise = sim_fault_time(s, "ptu", "garbage", "start");
  const auto g = first_after(s, "fault", noise, [](const json& e) {
    return e["device"] == "ptu" && e["what"] == "garbage";
  });
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->at("recovered").get<bool>());

  // No position records while the PTU is out, and position feedback again after each recovery.
  for (const auto& p : of_type(s, "ptu"))
    EXPECT_FALSE(p["t"] > u->down["t"].get<double>() + 0.1 && p["t"] < u->up["t"].get<double>())
        << "a ptu record while the PTU was unplugged: " << p.dump();
  EXPECT_TRUE(first_after(s, "ptu", u->up["t"].get<double>(), [](const json&) { return true; }));

  // The PTU was halted: the driver's `h` after each reconnect, and the loop's halt when the
  // garbage came over a working line (ptu.log: "<seconds> > h").
  std::ifstream log(s.folder / "ptu.log");
  std::string line;
  int halts = 0;
  while (std::getline(log, line))
    if (line.size() > 4 && line.substr(line.find(' ') + 1, 3) == "> h") ++halts;
  EXPECT_GE(halts, 3) << "reconnect after unplug, after silence, and the garbage";

  const auto hs = holds(s);
  ASSERT_GE(hs.size(), 3u);
  expect_no_action_starts_while_held(s);
  expect_head_still_while_held(s);
  expect_ladder_completed(s);

  // The waits stood still: between two ladder actions around a hold lies the 4 s response wait
  // plus at least the held time.
  std::vector<double> starts;
  for (const auto& a : of_type(s, "action"))
    if (a["phase"] == "start" && a["action"] != "AWAY") starts.push_back(a["t"]);
  ASSERT_EQ(starts.size(), 3u);
  for (const Hold& h : hs) {
    for (std::size_t i = 0; i + 1 < starts.size(); ++i) {
      if (h.start > starts[i] && h.end < starts[i + 1]) {
        EXPECT_GE(starts[i + 1] - starts[i], 4.0 + (h.end - h.start) - 0.1)
            << "the hold " << h.start << "–" << h.end << " was counted as waiting";
      }
    }
  }
}

double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The participant perceives the robot through its devices alone: a PTU that is out when the
// head turn starts (unplugged, or silent: the command goes into the void) moves no head, so a
// participant who always answers a head turn does not answer — until the unit is back and the
// resumed turn really moves the head. (A participant who reacted to what the behaviour intended
// would answer within about a second of the turn's start.)
TEST(Faults, APtuThatIsOutDuringTheHeadTurnIsNoStimulus) {
  struct Run {
    std::string fault;
    std::shared_ptr<test_support::TempDir> dir = std::make_shared<test_support::TempDir>();
    std::unique_ptr<Process> p;
  };
  std::vector<Run> runs(2);
  runs[0].fault = "ptu:unplug@2.7+4";
  runs[1].fault = "ptu:silence@2.7+4";
  for (Run& r : runs) {
    const std::string cfg = r.dir->path() + "/ht.yaml";
    std::ofstream out(cfg);
    out << "session: {log_dir: logs, observe_s: 3}\n"
        << "output:\n  eyes: {display: none}\n  speech: {playback: false}\n"
        << "sim:\n  homing_s: 0.2\n  situation: NPFOV\n" << test_support::answering_only("ht");
    out.close();
    r.p = std::make_unique<Process>(
        kDaemon, std::vector<std::string>{"--config", cfg, "--sim", "--condition", "M1", "--seed",
                                          "3", "--session", "s", "--duration", "16",
                                          "--sim-fault", r.fault},
        std::map<std::string, std::string>{}, r.dir->path());
  }
  for (Run& r : runs) {
    ASSERT_EQ(r.p->wait_exit(120s), 0) << r.fault << ": " << r.p->err();
    Session s;
    s.dir = r.dir;
    s.folder = fs::path(r.dir->path()) / "logs" / "s";
    s.ev = read_events(s.folder / "events.jsonl");
    const double back = sim_fault_time(s, "ptu", r.fault.substr(4, r.fault.find('@') - 4), "end");
    // The head turn started while the unit was out (or the hold caught it first: then no HT
    // started before the unit was back, and nothing could be perceived anyway).
    const auto ht = first_after(s, "action", 0.0, [](const json& e) {
      return e["action"] == "HT" && e["phase"] == "start";
    });
    ASSERT_TRUE(ht) << r.fault << ": no head turn at all";
    // The participant did not answer before the head could move: every truth record up to the
    // unit's return shows them viewing the paintings.
    for (const auto& e : of_type(s, "truth")) {
      if (e["t"].get<double>() > back) break;
      ASSERT_EQ(e["phase"], "viewing") << r.fault << ": the participant answered a head that did "
                                       << "not move (HT at " << ht->at("t") << "): " << e.dump();
    }
    // Once the unit is back the turn moves the head and they answer it.
    const auto episode = first_after(s, "episode", 0.0, [](const json&) { return true; });
    ASSERT_TRUE(episode) << r.fault;
    EXPECT_EQ(episode->at("outcome"), "success") << r.fault << ": " << episode->dump();
    EXPECT_EQ(episode->at("response_action"), "HT") << episode->dump();
    const auto answer = first_after(s, "truth", back, [](const json& e) {
      return e["phase"] != "viewing";
    });
    ASSERT_TRUE(answer) << r.fault;
    std::cout << r.fault << ": HT started at " << ht->at("t") << " s, the unit back at " << back
              << " s, the participant answered at " << answer->at("t") << " s\n";
  }
}

TEST(Faults, AVanishedCameraIsAFaultRecordAndTheDaemonCarriesOn) {
  // The robot's daemon (not --sim) with its person camera on a network stream that goes away
  // until the daemon has recorded the fault, then comes back; laser and PTU disabled, no forehead
  // camera.
  const unsigned short port = test_support::free_port();
  test_support::MjpegServer camera(port);
  ASSERT_TRUE(camera.start());
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/robot.yaml";
  std::ofstream(cfg) << "session: {log_dir: logs, observe_s: 2}\n"
                     << "vision: {fdm: {device: none}}\n"
                     << "output:\n  eyes: {display: none}\n  speech: {playback: false}\n";
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/video.mjpg";
  Process p(kDaemon, {"--config", cfg, "--laser-port", "none", "--ptu-port", "none", "--camera",
                      url, "--duration", "20", "--session", "cam"},
            {}, dir.path());
  // Pull the camera once it delivers (the robot's start-up loads the vision models first, which
  // takes seconds under the sanitizers): the first `head` record says frames arrive.
  const fs::path events = fs::path(dir.path()) / "logs" / "cam" / "events.jsonl";
  const auto is_camera_fault = [](const json& e, bool recovered) {
    return e["type"] == "fault" && e["device"] == "camera" && e["recovered"] == recovered;
  };
  ASSERT_TRUE(wait_for_record(events, 60s, [](const json& e) { return e["type"] == "head"; }))
      << "no head record within 60 s";
  // A fault from before the pull (a stream that stalled on a busy machine) is not this one: the
  // loop stamps records with its tick time, so this one comes after the last tick on record now.
  double t_before_pull = 0.0;
  for (const auto& e : records_so_far(events))
    if (e["type"] == "state" || e["type"] == "fault" || e["type"] == "hold")
      t_before_pull = std::max(t_before_pull, e["t"].get<double>());
  const auto stopped_at = std::chrono::steady_clock::now();
  camera.stop();
  // The daemon notices: the stream ends (or its 2 s read timeout passes), the loop records it.
  const auto down = wait_for_record(events, 15s, [&](const json& e) {
    return is_camera_fault(e, false) && e["t"].get<double>() > t_before_pull;
  });
  const auto down_seen_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(down) << "no camera fault record within 15 s of pulling the stream";
  EXPECT_EQ(down->at("what"), "silent");  // a stream that stops delivering (not a /dev node)
  ASSERT_TRUE(camera.start()) << camera.error();
  const auto restarted_at = std::chrono::steady_clock::now();
  const double t_down = down->at("t").get<double>();
  const auto up = wait_for_record(events, 15s, [&](const json& e) {
    return is_camera_fault(e, true) && e["t"].get<double>() >= t_down;
  });
  const auto up_seen_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(up) << "no camera recovery record within 15 s of the stream coming back";
  ASSERT_EQ(p.wait_exit(90s), 0) << p.err();

  Session s;
  s.folder = fs::path(dir.path()) / "logs" / "cam";
  s.ev = read_events(s.folder / "events.jsonl");
  expect_whole_record(s, 1);
  const auto c = fault_span(s, "camera", t_down, down->at("what").get<std::string>());
  ASSERT_TRUE(c) << "no camera fault/recovery pair";
  EXPECT_EQ(c->down, *down);
  EXPECT_EQ(c->up, *up);
  // The outage as the daemon measured it (session clock) against what this test saw (the same
  // monotonic clock): the fault was on record before the stream came back, and the recovery
  // after it, so the daemon's outage spans at least restart − (fault seen) and at most
  // (recovery seen) − (stream pulled). 5 ms: down_s is rounded to the millisecond.
  const double down_for = c->up["down_s"];
  EXPECT_NEAR(down_for, c->up["t"].get<double>() - t_down, 0.005);
  EXPECT_GE(down_for, seconds_between(down_seen_at, restarted_at) - 0.005);
  EXPECT_LE(down_for, seconds_between(stopped_at, up_seen_at) + 0.005);
  // The camera's promise (CameraCapture): a stream that stops delivering is reopened every
  // reconnect_interval_s (1 s); an open that finds the server back connects at once (it gives up
  // only after its 2 s open timeout). So the recovery comes within 1 s + 2 s of the restart; the
  // second allowed beyond that covers the loop's tick and the record reaching the file.
  EXPECT_LT(seconds_between(restarted_at, up_seen_at), 1.0 + 2.0 + 1.0 * kSlack);
  // While the camera was out the FSM held, from the fault to (at least) the recovery.
  bool held = false;
  for (const Hold& h : holds(s))
    held = held || (h.start <= t_down + 1e-6 && h.end >= c->up["t"].get<double>());
  EXPECT_TRUE(held) << "no hold brackets the camera outage " << t_down << "–" << c->up["t"];
  // Head observations (not visible: the image has no face) before and after the outage.
  EXPECT_TRUE(first_after(s, "head", c->up["t"].get<double>(), [](const json&) { return true; }))
      << "no head record after the camera came back";
  std::cout << "camera: out for " << down_for << " s; fault on record "
            << seconds_between(stopped_at, down_seen_at) << " s after the pull, recovery "
            << seconds_between(restarted_at, up_seen_at) << " s after the restart\n";
}

TEST(Faults, PlannedFaultsAreCheckedOnTheCommandLine) {
  for (const char* bad : {"laser:unplug", "camera:unplug@3", "laser:melt@3", "ptu:silence@-1",
                          "ptu:silence@5+0", "laser:unplug@x"}) {
    Process p(kDaemon, {"--sim", "--sim-fault", bad});
    EXPECT_EQ(p.wait_exit(20s), 2) << bad;
    EXPECT_NE(p.err().find("--sim-fault"), std::string::npos) << bad << ": " << p.err();
  }
  Process overlap(kDaemon, {"--sim", "--sim-fault", "ptu:unplug@5+3", "--sim-fault", "ptu:silence@6"});
  EXPECT_EQ(overlap.wait_exit(20s), 2);
  EXPECT_NE(overlap.err().find("overlap"), std::string::npos) << overlap.err();
  Process fast(kDaemon, {"--sim", "--fast", "--sim-fault", "ptu:unplug@5+3"});
  EXPECT_EQ(fast.wait_exit(20s), 2) << "planned faults need real time (the emulators' ptys)";
  Process robot(kDaemon, {"--sim-fault", "ptu:unplug@5+3"});
  EXPECT_EQ(robot.wait_exit(20s), 2) << "planned faults need --sim";
}

}  // namespace
}  // namespace eyecontact
