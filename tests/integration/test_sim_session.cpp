// The simulated lab (issue 7) through the real eyecontactd binary: fast lockstep sessions are
// byte-for-byte reproducible, the particle filter's tracks agree with the virtual participant's
// true pose, every method climbs its ladder in every situation, and the real-time mode (ptys,
// threads) writes the same kinds of records as the fast one.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "eyecontact/behaviour/method_table.hpp"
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
using test_support::slurp;

const std::string kDaemon = EYECONTACTD_PATH;
const std::string kTool = EYECONTACT_PATH;


// One fast session in `cwd` with a relative --log-dir, so that two runs from different folders
// have the same effective config (and config_sha256).
fs::path run_fast(const std::string& cwd, std::vector<std::string> extra) {
  std::vector<std::string> args = {"--sim", "--fast", "--log-dir", "logs", "--session", "s"};
  args.insert(args.end(), extra.begin(), extra.end());
  Process p(kDaemon, args, {}, cwd);
  EXPECT_EQ(p.wait_exit(120s), 0) << p.err();
  return fs::path(cwd) / "logs" / "s";
}

TEST(FastSim, TheSameSeedGivesAByteIdenticalRecord) {
  test_support::TempDir a, b, c;
  const fs::path ra = run_fast(a.path(), {"--seed", "11", "--situation", "OFOV"});
  const fs::path rb = run_fast(b.path(), {"--seed", "11", "--situation", "OFOV"});
  const fs::path rc = run_fast(c.path(), {"--seed", "12", "--situation", "OFOV"});
  const std::string ea = slurp(ra / "events.jsonl");
  ASSERT_GT(ea.size(), 10000u);
  EXPECT_TRUE(ea == slurp(rb / "events.jsonl")) << "same seed, different records";
  EXPECT_FALSE(ea == slurp(rc / "events.jsonl")) << "another seed gave the same session";
  // The device dialogue is reproducible too: the laser's exact bytes.
  EXPECT_TRUE(slurp(ra / "laser.scip") == slurp(rb / "laser.scip"));
  // The whole session ran: devices, tracker, participant and an episode.
  const auto ev = read_events(ra / "events.jsonl");
  std::set<std::string> types;
  for (const auto& e : ev) types.insert(e["type"].get<std::string>());
  for (const char* t : {"session_start", "truth", "body", "ptu", "situation", "state", "action",
                        "episode", "session_end"})
    EXPECT_TRUE(types.count(t)) << t;
  EXPECT_EQ(ev.back()["type"], "session_end");
  EXPECT_EQ(ev.back()["ticks"], 3601);
  EXPECT_TRUE(ev.front()["wall_time_utc"].is_null());
}

// Nearest truth record (10 Hz) to each body record of the target.
struct TrackError {
  int n = 0;
  double pos_rms_m = 0, pos_max_m = 0, theta_rms_deg = 0;
};

TrackError body_vs_truth(const std::vector<nlohmann::json>& ev) {
  std::vector<std::pair<double, nlohmann::json>> truth;
  for (const auto& e : ev)
    if (e["type"] == "truth") truth.emplace_back(e["t"].get<double>(), e["body"]);
  TrackError r;
  if (truth.empty()) {
    // Nothing to compare with (and no record to look up below): a failure, not a crash.
    ADD_FAILURE() << "the record has no truth records";
    return r;
  }
  double se = 0, sa = 0;
  for (const auto& e : ev) {
    if (e["type"] != "body" || !e["target"].get<bool>()) continue;
    const double t = e["t"].get<double>();
    auto it = std::lower_bound(truth.begin(), truth.end(), t,
                               [](const auto& a, double v) { return a.first < v; });
    if (it == truth.end()) --it;
    if (it != truth.begin() && std::abs(std::prev(it)->first - t) < std::abs(it->first - t)) --it;
    const auto& tb = it->second;
    const double d = std::hypot(e["x"].get<double>() - tb["x"].get<double>(),
                                e["y"].get<double>() - tb["y"].get<double>());
    // The ellipse is symmetric: θ and θ + 180° are the same body outline.
    double a = std::fmod(e["theta_deg"].get<double>() - tb["theta_deg"].get<double>() + 450.0,
                         180.0) - 90.0;
    se += d * d;
    sa += a * a;
    r.pos_max_m = std::max(r.pos_max_m, d);
    ++r.n;
  }
  if (r.n > 0) {
    r.pos_rms_m = std::sqrt(se / r.n);
    r.theta_rms_deg = std::sqrt(sa / r.n);
  }
  return r;
}

TEST(FastSim, BodyTracksAgreeWithTheParticipantsTruePose) {
  // The BTM's targets (docs/tracking.md): θ RMS ≤ 4°, position RMS ≤ 2 cm, in every situation
  // (the body turned toward the robot for CFOV, away from the laser for OFOV).
  for (const char* situation : {"CFOV", "NPFOV", "FPFOV", "OFOV"}) {
    test_support::TempDir dir;
    const fs::path s = run_fast(dir.path(), {"--seed", "5", "--situation", situation});
    const TrackError e = body_vs_truth(read_events(s / "events.jsonl"));
    // 10 Hz for 120 s, minus the filter's birth.
    EXPECT_GT(e.n, 1150) << situation;
    EXPECT_LT(e.pos_rms_m, 0.020) << situation;
    EXPECT_LT(e.pos_max_m, 0.060) << situation;
    EXPECT_LT(e.theta_rms_deg, 4.0) << situation;
    std::cout << "[ truth    ] " << situation << ": " << e.n << " scans, position RMS "
              << e.pos_rms_m * 1e3 << " mm (max " << e.pos_max_m * 1e3 << " mm), orientation RMS "
              << e.theta_rms_deg << "°\n";
  }
}

TEST(FastSim, EveryMethodClimbsItsLadderInEverySituation) {
  // A participant who never answers: each session runs its whole ladder, then turns away.
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/never.yaml";
  {
    std::ofstream out(cfg);
    out << "session: {log_dir: logs, duration_s: 100, observe_s: 30}\n"
        << "output:\n  speech: {playback: false}\n"
        << "sim:\n" << test_support::never_answering_response();
  }
  const MethodTable table = default_method_table();
  for (const char* method : {"M1", "M2", "M3", "M4"}) {
    for (const char* situation : {"CFOV", "NPFOV", "FPFOV", "OFOV"}) {
      const std::string id = std::string(method) + "-" + situation;
      Process p(kDaemon, {"--config", cfg, "--sim", "--fast", "--condition", method,
                          "--situation", situation, "--seed", "3", "--session", id},
                {}, dir.path());
      ASSERT_EQ(p.wait_exit(60s), 0) << id << ": " << p.err();
      std::vector<std::string> started;
      nlohmann::json episode;
      const auto events = read_events(fs::path(dir.path()) / "logs" / id / "events.jsonl");
      for (const auto& e : events) {
        if (e["type"] == "action" && e["phase"] == "start")
          started.push_back(e["action"].get<std::string>());
        if (e["type"] == "episode") episode = e;
        // The paper's motions as the PTU feedback measured them (§4.3: HT at 120°/s, HS ±30°
        // at 240°/s), on the simulated lab's full-step PTU-D46-17.
        if (e["type"] == "action" && e["phase"] == "end" && e["action"] == "HT") {
          EXPECT_NEAR(e["peak_speed_deg_s"].get<double>(), 120.0, 12.0) << id << " " << e.dump();
        }
        if (e["type"] == "action" && e["phase"] == "end" && e["action"] == "HS") {
          EXPECT_GE(e["peak_speed_deg_s"].get<double>(), 220.0) << id << " " << e.dump();
          EXPECT_NEAR(e["swing_deg"].get<double>(), 60.0, 5.0) << id << " " << e.dump();
        }
      }
      ASSERT_FALSE(events.empty()) << id;
      for (const char* motion : {"HT", "HS", "AWAY"})
        EXPECT_TRUE(events.front()["ptu"]["reach"][motion]["reachable"].get<bool>()) << id;
      ASSERT_FALSE(episode.is_null()) << id;
      EXPECT_EQ(episode["situation"], situation) << id << ": the SRM recognised another situation";
      EXPECT_EQ(episode["outcome"], "failure") << id;
      std::vector<std::string> expected;
      for (Action a : table.find(method)->ladder(*parse_situation(situation)))
        expected.emplace_back(to_string(a));
      EXPECT_EQ(episode["actions"].get<std::vector<std::string>>(), expected) << id;
      expected.emplace_back("AWAY");  // no answer: the robot gives up and looks away
      EXPECT_EQ(started, expected) << id;
    }
  }
}

// A unit that cannot do the method's head shake: the factory half-step PTU-D46-17 (PU 2902
// pos/s = 149°/s, PA 2000 pos/s²). The operator log warns, session_start carries what the unit
// reaches, and the shake's end record shows what the head really did.
TEST(FastSim, AUnitThatCannotShakeAt240SaysSoAndTheRecordShowsWhatItDid) {
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/half.yaml";
  std::ofstream(cfg) << "session: {log_dir: logs, duration_s: 100, observe_s: 30}\n"
                     << "output:\n  speech: {playback: false}\n"
                     << "sim:\n  ptu_step_mode: half\n  ptu_accel_deg_s2: 102.9\n"
                     << test_support::never_answering_response();
  Process p(kDaemon, {"--config", cfg, "--sim", "--fast", "--condition", "M2", "--situation",
                      "FPFOV", "--seed", "3", "--session", "h"},
            {}, dir.path());
  ASSERT_EQ(p.wait_exit(60s), 0) << p.err();
  const fs::path folder = fs::path(dir.path()) / "logs" / "h";
  const auto events = read_events(folder / "events.jsonl");
  ASSERT_FALSE(events.empty());
  const nlohmann::json& ptu = events.front()["ptu"];
  ASSERT_TRUE(ptu.is_object()) << events.front().dump();
  EXPECT_NEAR(ptu["pan_resolution_arcsec"].get<double>(), 185.1428, 1e-4);
  EXPECT_NEAR(ptu["pan_upper_speed_deg_s"].get<double>(), 149.25, 0.01);
  const nlohmann::json& hs = ptu["reach"]["HS"];
  EXPECT_FALSE(hs["reachable"].get<bool>());
  EXPECT_EQ(hs["speed_deg_s"], 240);
  EXPECT_NEAR(hs["peak_speed_deg_s"].get<double>(), 93.9, 0.2);  // sqrt(PA·60° + PB²)
  EXPECT_TRUE(ptu["reach"]["HT"]["reachable"].get<bool>());
  const std::string log = slurp(folder / "operator.log");
  EXPECT_NE(log.find("PTU cannot move as configured: HS 240.0°/s over 60.0°: reaches 93.9°/s"),
            std::string::npos)
      << log;
  int shakes = 0;
  for (const auto& e : events) {
    if (e["type"] != "action" || e["phase"] != "end" || e["action"] != "HS") continue;
    EXPECT_LT(e["peak_speed_deg_s"].get<double>(), 96.0) << e.dump();
    EXPECT_GT(e["peak_speed_deg_s"].get<double>(), 80.0) << e.dump();
    EXPECT_NEAR(e["swing_deg"].get<double>(), 60.0, 1.0) << e.dump();
    ++shakes;
  }
  EXPECT_EQ(shakes, 1);
}

TEST(RealTimeSim, WritesTheSameKindsOfRecordsAsTheFastMode) {
  // Real time: ptys, emulator and worker threads, the steady clock. Long enough for the laser
  // to stream and the PTU to answer; the episode's records need the observation phase to end.
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/short.yaml";
  std::ofstream(cfg) << "session: {log_dir: logs, observe_s: 2}\n"
                     << "output:\n  eyes: {display: none}\n  speech: {playback: false}\n"
                     << "sim:\n  homing_s: 0.2\n  situation: CFOV\n";
  auto kinds = [&](bool fast, const std::string& id) {
    std::vector<std::string> args = {"--config", cfg, "--sim", "--duration", "12", "--seed", "2",
                                     "--session", id};
    if (fast) args.push_back("--fast");
    Process p(kDaemon, args, {}, dir.path());
    EXPECT_EQ(p.wait_exit(90s), 0) << p.err();
    std::set<std::string> types;
    for (const auto& e : read_events(fs::path(dir.path()) / "logs" / id / "events.jsonl"))
      types.insert(e["type"].get<std::string>());
    return types;
  };
  const std::set<std::string> fast = kinds(true, "fast");
  const std::set<std::string> real = kinds(false, "real");
  for (const char* t : {"session_start", "truth", "body", "ptu", "situation", "state", "action",
                        "loop_stats", "session_end"})
    EXPECT_TRUE(fast.count(t)) << "fast lacks " << t;
  EXPECT_EQ(fast, real);
}

TEST(Study, RunsTheMixedDesignInFastSimulation) {
  test_support::TempDir dir;
  const std::string out = dir.path() + "/study";
  Process p(kTool, {"study", "--participants", "4", "--seed", "7", "--out", out, "--jobs", "2",
                    "--duration", "90", "--quiet"});
  ASSERT_EQ(p.wait_exit(300s), 0) << p.out() << p.err();
  EXPECT_NE(p.out().find("16 sessions (16 run)"), std::string::npos) << p.out();
  const auto manifest = nlohmann::json::parse(slurp(fs::path(out) / "study.json"));
  ASSERT_EQ(manifest["sessions"].size(), 16u);
  EXPECT_TRUE(manifest["complete"].get<bool>());
  std::set<std::string> situations;
  std::map<std::string, std::set<std::string>> methods_of;
  std::map<std::string, std::set<int>> positions_of_method;
  for (const auto& s : manifest["sessions"]) {
    const std::string id = s["session"];
    EXPECT_EQ(s["exit_code"], 0) << id;
    methods_of[s["participant"]].insert(s["method"].get<std::string>());
    positions_of_method[s["method"]].insert(s["position"].get<int>());
    situations.insert(s["situation"].get<std::string>());
    const auto ev = read_events(fs::path(out) / id / "events.jsonl");
    ASSERT_FALSE(ev.empty()) << id;
    EXPECT_EQ(ev.front()["condition"], s["method"]) << id;
    EXPECT_EQ(ev.front()["participant"], s["participant"]) << id;
    EXPECT_EQ(ev.front()["situation"], s["situation"]) << id;
    EXPECT_FALSE(fs::exists(fs::path(out) / id / "laser.scip")) << "captures are off by default";
  }
  // Situation between participants (4 → one each), method within (all four each), and the
  // Latin square puts every method in every position across the four participants.
  EXPECT_EQ(situations.size(), 4u);
  for (const auto& [participant, methods] : methods_of) EXPECT_EQ(methods.size(), 4u) << participant;
  for (const auto& [method, positions] : positions_of_method)
    EXPECT_EQ(positions.size(), 4u) << method;
  // A study folder is never reused.
  Process again(kTool, {"study", "--participants", "4", "--out", out, "--quiet"});
  EXPECT_EQ(again.wait_exit(30s), 73);
}

}  // namespace
}  // namespace eyecontact
