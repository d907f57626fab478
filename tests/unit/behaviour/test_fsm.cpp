// The eye-contact FSM (paper §4.3, §6.3–6.4) on a virtual timeline: 10 ms ticks
// so every duration of the paper (60 s, 4 s, 3 s) is a whole number of ticks and times compare exactly.
// A scripted participant answers one chosen action after a latency and gazes for a duration; a
// scripted PTU finishes motions after 0.5 s and speech after 1 s.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "eyecontact/behaviour/fsm.hpp"
#include "eyecontact/behaviour/states.hpp"
#include "test_support/memory_sink.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using enum Action;

constexpr Nanos kTick = 10ms;

// The tests' room: the robot head at (1.5, 1) facing −x (pan zero), the target at the origin
// (not the config's default room: the expected pans below are worked out for this one).
FsmParams test_params() {
  FsmParams p;
  p.robot_head = Pose2{1.5, 1.0, kPi};
  return p;
}

struct Script {
  std::optional<Action> respond_to;  // the first action of this kind is answered
  Nanos latency = 730ms;             // from the action's start to the crossing
  Nanos gaze = 2510ms;               // crossing duration
  Nanos motion = 500ms;              // HT / HS / AWAY completion
  Nanos speech = 1000ms;             // RT completion
  Situation situation = Situation::NPFOV;
  bool measured = true;              // the PTU meter reports on each head action
};

class Sim {
 public:
  Sim(const MethodSpec& method, Script script, FsmParams params = test_params())
      : script_(script), fsm_(params, method, sink) {
    in_.situation = script.situation;
    in_.target_present = true;
    in_.target_x_m = 0.0;
    in_.target_y_m = 0.0;
  }
  Sim(std::string_view method, Script script, FsmParams params = test_params())
      : Sim(*default_method_table().find(method), script, params) {}

  // One tick at the current time, then time advances.
  void step(OperatorOverride op = OperatorOverride::kNone) {
    in_.now = now_;
    in_.op = op;
    if (motion_due_ && now_ >= *motion_due_) {
      in_.motion_done_seq = motion_seq_;
      in_.pan_rad = motion_pan_;
      // A stand-in for the PTU meter: figures that name the command they measured.
      if (script_.measured)
        in_.motion = {motion_seq_, 10 + motion_seq_, deg_to_rad(100.0 + motion_seq_),
                      deg_to_rad(50.0 + motion_seq_)};
      motion_due_.reset();
    }
    if (speech_due_ && now_ >= *speech_due_) {
      in_.speech_done_seq = speech_seq_;
      speech_due_.reset();
    }
    if (cross_at_ && now_ >= *cross_at_) {
      in_.gaze_crossing = true;
      cross_at_.reset();
      uncross_at_ = now_ + script_.gaze;
    }
    if (uncross_at_ && now_ >= *uncross_at_) {
      in_.gaze_crossing = false;
      uncross_at_.reset();
    }
    const CommandList& out = fsm_.tick(in_);
    for (const Command& c : out) {
      commands.push_back({now_, c});
      switch (c.kind) {
        case Command::Kind::kHeadTurn:
        case Command::Kind::kHeadShake:
        case Command::Kind::kAway:
          motion_due_ = now_ + script_.motion;
          motion_seq_ = c.seq;
          motion_pan_ = c.pan_rad;
          break;
        case Command::Kind::kSay:
          speech_due_ = now_ + script_.speech;
          speech_seq_ = c.seq;
          break;
        case Command::Kind::kBlink:
          break;
      }
      const std::optional<Action> a = action_of(c.kind);
      if (a && a == script_.respond_to && !answered_) {
        answered_ = true;
        cross_at_ = now_ + script_.latency;
      }
    }
    now_ += kTick;
  }
  void run_for(Nanos d) {
    const Nanos end = now_ + d;
    while (now_ < end) step();
  }
  void run_until_done(Nanos limit = 200s) {
    while (!fsm_.done() && now_ < limit) step();
  }

  std::vector<json> records(std::string_view type = {}) const {
    std::vector<json> out;
    for (const auto& l : sink.lines) {
      json j = json::parse(l);
      if (type.empty() || j["type"] == type) out.push_back(j);
    }
    return out;
  }
  json episode() const {
    auto e = records("episode");
    EXPECT_EQ(e.size(), 1u);
    return e.empty() ? json{} : e[0];
  }
  // "type:detail" per record, for order checks.
  std::vector<std::string> trace() const {
    std::vector<std::string> out;
    for (const json& j : records()) {
      const std::string type = j["type"];
      if (type == "state") out.push_back("state:" + j["from"].get<std::string>() + ">" +
                                         j["to"].get<std::string>());
      else if (type == "action") out.push_back("action:" + j["action"].get<std::string>() + ":" +
                                               j["phase"].get<std::string>());
      else if (type == "gaze") out.push_back(std::string("gaze:") + (j["crossing"] ? "1" : "0"));
      else out.push_back(type + ":" + j["outcome"].get<std::string>());
    }
    return out;
  }
  // Seconds of the first record of `type` whose `key` equals `value`.
  double t_of(std::string_view type, std::string_view key, std::string_view value,
              int nth = 0) const {
    for (const json& j : records(type))
      if (j[std::string(key)] == value && nth-- == 0) return j["t"].get<double>();
    ADD_FAILURE() << "no " << type << " with " << key << "=" << value;
    return -1;
  }

  static std::optional<Action> action_of(Command::Kind k) {
    switch (k) {
      case Command::Kind::kHeadTurn: return HT;
      case Command::Kind::kHeadShake: return HS;
      case Command::Kind::kSay: return RT;
      case Command::Kind::kBlink: return BLINK;
      case Command::Kind::kAway: return std::nullopt;
    }
    return std::nullopt;
  }

  test_support::MemorySink sink;
  std::vector<std::pair<Nanos, Command>> commands;
  FsmInput in_;
  Nanos now_{0};

  EyeContactFsm& fsm() { return fsm_; }

 private:
  Script script_;
  EyeContactFsm fsm_;
  std::optional<Nanos> motion_due_, speech_due_, cross_at_, uncross_at_;
  std::uint32_t motion_seq_ = 0, speech_seq_ = 0;
  double motion_pan_ = 0.0;
  bool answered_ = false;
};

TEST(Fsm, M1RespondsToHtRecordsInOrder) {
  Sim sim("M1", Script{.respond_to = HT});
  sim.run_until_done();
  // The gaze ends (60.73 + 2.51 = 63.24 s) before the blink does (63.73 s).
  std::vector<std::string> got = sim.trace();
  const std::vector<std::string> want_exact{
      "state:IDLE>OBSERVE",       "state:OBSERVE>WAIT_SITUATION", "state:WAIT_SITUATION>ACT",
      "action:HT:start",          "action:HT:end",                "state:ACT>WAIT_RESPONSE",
      "gaze:1",                   "state:WAIT_RESPONSE>AWARE",    "action:BLINK:start",
      "gaze:0",                   "action:BLINK:end",             "state:AWARE>AWAY",
      "action:AWAY:start",        "action:AWAY:end",              "state:AWAY>DONE",
      "episode:success"};
  EXPECT_EQ(got, want_exact);

  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "WAIT_SITUATION"), 60.0);
  EXPECT_DOUBLE_EQ(sim.t_of("action", "phase", "start"), 60.0);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "WAIT_RESPONSE"), 60.5);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "AWARE"), 60.73);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "AWAY"), 63.73);  // BLINK 3 s
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "DONE"), 64.23);

  const json ht = sim.records("action")[0];
  // Robot head at (1.5, 1) facing −x (pan zero); target at the origin: 33.69° counter-clockwise.
  EXPECT_NEAR(ht["pan_deg"].get<double>(), 33.69, 0.01);
  EXPECT_DOUBLE_EQ(ht["speed_deg_s"].get<double>(), 120.0);

  const json e = sim.episode();
  EXPECT_EQ(e["outcome"], "success");
  EXPECT_EQ(e["method"], "M1");
  EXPECT_EQ(e["situation"], "NPFOV");
  EXPECT_EQ(e["actions"], json::array({"HT"}));
  EXPECT_EQ(e["response_action"], "HT");
  EXPECT_NEAR(e["response_latency_s"].get<double>(), 0.73, 1e-9);
  EXPECT_NEAR(e["gaze_time_s"].get<double>(), 2.51, 1e-9);
  EXPECT_EQ(e["gaze_censored"], false);
}

TEST(Fsm, M2RespondsToHsAfterHtFails) {
  Sim sim("M2", Script{.respond_to = HS, .latency = 1200ms});
  sim.run_until_done();
  // HT 60.0–60.5, 4 s wait to 64.5, HS 64.5, crossing at 65.7.
  EXPECT_DOUBLE_EQ(sim.t_of("action", "action", "HS"), 64.5);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "AWARE"), 65.7);
  const json hs = sim.records("action")[2];
  EXPECT_EQ(hs["action"], "HS");
  EXPECT_NEAR(hs["pan_deg"].get<double>(), 33.69, 0.01);  // centred where HT left the head
  EXPECT_DOUBLE_EQ(hs["amplitude_deg"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(hs["speed_deg_s"].get<double>(), 240.0);
  const json e = sim.episode();
  EXPECT_EQ(e["actions"], json::array({"HT", "HS"}));
  EXPECT_EQ(e["response_action"], "HS");
  EXPECT_NEAR(e["response_latency_s"].get<double>(), 1.2, 1e-9);
}

TEST(Fsm, M3RespondsToRtAndWaitsWithoutBlink) {
  Sim sim("M3", Script{.respond_to = RT, .latency = 1500ms, .gaze = 1100ms,
                       .situation = Situation::OFOV});
  sim.run_until_done();
  // HT 60–60.5, wait to 64.5, HS 64.5–65.0, wait to 69.0, RT at 69.0, crossing 70.5.
  EXPECT_DOUBLE_EQ(sim.t_of("action", "action", "RT"), 69.0);
  EXPECT_EQ(sim.records("action")[4]["text"], "excuse me");
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "AWARE"), 70.5);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "AWAY"), 73.5);  // waits 3 s
  for (const json& a : sim.records("action")) EXPECT_NE(a["action"], "BLINK");
  for (const auto& [t, c] : sim.commands) EXPECT_NE(c.kind, Command::Kind::kBlink);
  const json e = sim.episode();
  EXPECT_EQ(e["situation"], "OFOV");
  EXPECT_EQ(e["actions"], json::array({"HT", "HS", "RT"}));
  EXPECT_EQ(e["response_action"], "RT");
  EXPECT_NEAR(e["response_latency_s"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(e["gaze_time_s"].get<double>(), 1.1, 1e-9);
}

TEST(Fsm, M4RespondsToRtAndBlinks) {
  Sim sim("M4", Script{.respond_to = RT, .latency = 1500ms});
  sim.run_until_done();
  const json blink = sim.records("action")[6];
  EXPECT_EQ(blink["action"], "BLINK");
  EXPECT_EQ(blink["phase"], "start");
  EXPECT_DOUBLE_EQ(blink["duration_s"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(blink["t"].get<double>(), 70.5);
  int blinks = 0;
  for (const auto& [t, c] : sim.commands) {
    if (c.kind == Command::Kind::kBlink) {
      ++blinks;
      EXPECT_EQ(t, 70500ms);
      EXPECT_DOUBLE_EQ(c.duration_s, 3.0);
    }
  }
  EXPECT_EQ(blinks, 1);
  EXPECT_EQ(sim.episode()["response_action"], "RT");
}

TEST(Fsm, NoResponseFailsAfterOneWaitPerRung) {
  struct Case {
    const char* method;
    int rungs;
    double away_t;  // 60 + each action's duration + 4 s per rung
  };
  for (const Case& c : {Case{"M1", 1, 60.0 + 0.5 + 4.0}, Case{"M2", 2, 60.0 + 2 * 4.5},
                        Case{"M3", 3, 60.0 + 2 * 4.5 + 5.0}, Case{"M4", 3, 60.0 + 2 * 4.5 + 5.0}}) {
    SCOPED_TRACE(c.method);
    Sim sim(c.method, Script{});
    sim.run_until_done();
    int waits = 0;
    for (const json& s : sim.records("state")) waits += s["to"] == "WAIT_RESPONSE";
    EXPECT_EQ(waits, c.rungs);
    EXPECT_NEAR(sim.t_of("state", "to", "AWAY"), c.away_t, 1e-9);
    const json e = sim.episode();
    EXPECT_EQ(e["outcome"], "failure");
    EXPECT_EQ(e["actions"].size(), static_cast<std::size_t>(c.rungs));
    EXPECT_TRUE(e["response_action"].is_null());
    EXPECT_TRUE(e["response_latency_s"].is_null());
    EXPECT_TRUE(e["gaze_time_s"].is_null());
    // The failed episode writes at DONE, after the head is AWAY.
    EXPECT_NEAR(e["t"].get<double>(), c.away_t + 0.5, 1e-9);
  }
}

TEST(Fsm, ObservationPeriodIsRespected) {
  Sim sim("M4", Script{.respond_to = HT, .situation = Situation::CFOV});
  sim.run_for(60s);  // ticks 0 … 59.99 s
  EXPECT_TRUE(sim.commands.empty());
  EXPECT_EQ(sim.fsm().state(), states::kObserve);
  sim.step();  // t = 60 s
  ASSERT_EQ(sim.commands.size(), 1u);
  EXPECT_EQ(sim.commands[0].first, 60s);
  EXPECT_EQ(sim.commands[0].second.kind, Command::Kind::kHeadTurn);
}

TEST(Fsm, UnknownSituationStartsNothing) {
  Sim sim("M4", Script{.respond_to = std::nullopt, .situation = Situation::UNKNOWN});
  sim.run_for(70s);
  EXPECT_TRUE(sim.commands.empty());
  EXPECT_EQ(sim.fsm().state(), states::kWaitSituation);
  sim.in_.situation = Situation::FPFOV;  // recognised later: the episode starts then
  sim.step();
  ASSERT_EQ(sim.commands.size(), 1u);
  sim.run_until_done();
  EXPECT_EQ(sim.episode()["situation"], "FPFOV");
}

TEST(Fsm, HeadActionEndRecordsCarryThePtuMeasure) {
  Sim sim("M4", Script{});
  sim.run_until_done();
  int head_ends = 0;
  for (const json& a : sim.records("action")) {
    if (a["phase"] != "end") continue;
    const std::string kind = a["action"];
    if (kind == "HT" || kind == "HS" || kind == "AWAY") {
      const auto seq = a["seq"].get<std::uint32_t>();
      EXPECT_NEAR(a["peak_speed_deg_s"].get<double>(), 100.0 + seq, 0.05) << a.dump();
      EXPECT_NEAR(a["swing_deg"].get<double>(), 50.0 + seq, 0.005) << a.dump();
      EXPECT_EQ(a["feedback_samples"], 10 + seq);
      ++head_ends;
    } else {
      EXPECT_FALSE(a.contains("peak_speed_deg_s")) << a.dump();
    }
  }
  EXPECT_GE(head_ends, 3);  // HT, HS, AWAY at least
}

TEST(Fsm, HeadActionEndRecordsSayNullWithoutAMeasure) {
  Script script;
  script.measured = false;
  Sim sim("M4", script);
  sim.run_until_done();
  int head_ends = 0;
  for (const json& a : sim.records("action")) {
    if (a["phase"] != "end" || a["action"] != "HT") continue;
    EXPECT_TRUE(a["peak_speed_deg_s"].is_null());
    EXPECT_TRUE(a["swing_deg"].is_null());
    EXPECT_EQ(a["feedback_samples"], 0);
    ++head_ends;
  }
  EXPECT_EQ(head_ends, 1);
}

TEST(Fsm, OperatorAbortDuringWait) {
  Sim sim("M4", Script{});
  sim.run_for(62s);
  EXPECT_EQ(sim.fsm().state(), states::kWaitResponse);
  sim.step(OperatorOverride::kAbort);
  EXPECT_EQ(sim.fsm().state(), states::kAway);
  sim.run_until_done();
  const json e = sim.episode();
  EXPECT_EQ(e["outcome"], "aborted");
  EXPECT_EQ(e["actions"], json::array({"HT"}));
}

TEST(Fsm, OperatorAbortDuringActionEndsIt) {
  Sim sim("M4", Script{});
  sim.run_for(60s + 2 * kTick);
  EXPECT_EQ(sim.fsm().state(), states::kAct);
  sim.step(OperatorOverride::kAbort);
  const auto actions = sim.records("action");
  ASSERT_GE(actions.size(), 3u);
  EXPECT_EQ(actions[1]["phase"], "end");
  EXPECT_EQ(actions[1]["reason"], "abort");
  EXPECT_EQ(actions[2]["action"], "AWAY");
}

TEST(Fsm, OperatorAbortBeforeTheEpisode) {
  Sim sim("M4", Script{});
  sim.run_for(10s);
  sim.step(OperatorOverride::kAbort);
  EXPECT_TRUE(sim.fsm().done());
  sim.run_for(60s);
  EXPECT_TRUE(sim.commands.empty());
  EXPECT_TRUE(sim.records("episode").empty());
}

TEST(Fsm, ForceNextSkipsTheWaitAndTheObservation) {
  Sim sim("M4", Script{.respond_to = HS});
  sim.run_for(10s);
  sim.step(OperatorOverride::kForceNext);  // ends the observation at 10 s
  EXPECT_EQ(sim.fsm().state(), states::kAct);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "WAIT_SITUATION"), 10.0);
  sim.run_for(1s);
  EXPECT_EQ(sim.fsm().state(), states::kWaitResponse);
  sim.step(OperatorOverride::kForceNext);  // HS at once, one rung only
  EXPECT_EQ(sim.fsm().state(), states::kAct);
  ASSERT_EQ(sim.commands.size(), 2u);
  EXPECT_EQ(sim.commands[1].second.kind, Command::Kind::kHeadShake);
  sim.run_until_done();
  EXPECT_EQ(sim.episode()["response_action"], "HS");
}

TEST(Fsm, ForceNextDuringActionEndsItAsForced) {
  Sim sim("M2", Script{});
  sim.run_for(60s + kTick);
  EXPECT_EQ(sim.fsm().state(), states::kAct);
  sim.step(OperatorOverride::kForceNext);
  const auto actions = sim.records("action");
  ASSERT_EQ(actions.size(), 3u);
  EXPECT_EQ(actions[1]["reason"], "forced");
  EXPECT_EQ(actions[2]["action"], "HS");
  sim.step(OperatorOverride::kForceNext);  // the ladder is exhausted: failure, AWAY
  EXPECT_EQ(sim.fsm().state(), states::kAway);
  sim.run_until_done();
  EXPECT_EQ(sim.episode()["outcome"], "failure");
}

TEST(Fsm, CrossingAlreadyPresentCountsAtOnce) {
  Sim sim("M1", Script{});
  sim.in_.gaze_crossing = true;  // the robot already faces a person who looks at it
  sim.run_for(60s + kTick);
  const json e = sim.records("state")[3];
  EXPECT_EQ(e["to"], "AWARE");
  sim.in_.gaze_crossing = false;
  sim.run_until_done();
  EXPECT_NEAR(sim.episode()["response_latency_s"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(sim.episode()["actions"], json::array({"HT"}));
}

TEST(Fsm, ActionTimesOutWithoutFeedback) {
  FsmParams p = test_params();
  p.action_timeout_s = 2.0;
  Sim sim("M1", Script{.respond_to = std::nullopt, .motion = 1000s}, p);  // the PTU never reports
  sim.run_for(63s);
  const auto actions = sim.records("action");
  ASSERT_GE(actions.size(), 2u);
  EXPECT_EQ(actions[1]["reason"], "timeout");
  EXPECT_DOUBLE_EQ(actions[1]["t"].get<double>(), 62.0);
}

TEST(Fsm, GazeOutlastingTheTimeoutIsCensored) {
  FsmParams p = test_params();
  p.gaze_end_timeout_s = 1.0;
  Sim sim("M1", Script{.respond_to = HT, .gaze = 100s}, p);
  sim.run_until_done();
  const json e = sim.episode();
  EXPECT_EQ(e["gaze_censored"], true);
  // crossing 60.73, AWARE 3 s, AWAY 0.5 s, DONE 1 s: 4.5 s.
  EXPECT_NEAR(e["gaze_time_s"].get<double>(), 4.5, 1e-9);
}

TEST(Fsm, HtAndAwayStayInsidePanLimits) {
  FsmParams p = test_params();
  // The target at the origin bears −146.31° from the head; pan zero at +43.69° puts it at
  // +170°, beyond the +159° limit.
  p.robot_head = Pose2{1.5, 1.0, deg_to_rad(43.69)};
  p.rest_pan_rad = deg_to_rad(400.0);
  Sim sim("M1", Script{}, p);
  sim.run_until_done();
  for (const auto& [t, c] : sim.commands) {
    EXPECT_LE(c.pan_rad, p.pan_max_rad);
    EXPECT_GE(c.pan_rad, p.pan_min_rad);
  }
  EXPECT_DOUBLE_EQ(sim.commands[0].second.pan_rad, p.pan_max_rad);
  EXPECT_DOUBLE_EQ(sim.commands.back().second.pan_rad, p.pan_max_rad);  // AWAY at 400° too
}

TEST(Fsm, M5DefinedOnlyInYamlWorks) {
  const MethodTable t = load_method_table(R"(
methods:
  M5:
    awareness: BLINK
    awareness_s: 2.0
    ladder: [HT, HS, RT]
    situations:
      OFOV: [RT, BLINK]
)",
                                          "m5.yaml");
  Sim sim(*t.find("M5"), Script{.respond_to = BLINK, .latency = 400ms,
                                .situation = Situation::OFOV});
  sim.run_until_done();
  // RT 60–61, wait to 65, BLINK (as an attention action, 3 s) from 65; crossing 65.4.
  const json e = sim.episode();
  EXPECT_EQ(e["method"], "M5");
  EXPECT_EQ(e["actions"], json::array({"RT", "BLINK"}));
  EXPECT_EQ(e["response_action"], "BLINK");
  EXPECT_NEAR(e["response_latency_s"].get<double>(), 0.4, 1e-9);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "AWAY"), 67.4);  // awareness 2 s
}

}  // namespace
}  // namespace eyecontact

namespace eyecontact {
namespace {

// Device faults (issue 9): FsmInput::hold freezes the states from WAIT_SITUATION on; their timers
// stand still and carry on afterwards.
TEST(FsmHold, TheResponseWaitDoesNotCountTheHeldTime) {
  Sim plain("M4", Script{});
  plain.run_until_done();
  const double hs_plain = plain.t_of("action", "action", "HS");  // 60.5 + 4 = 64.5
  EXPECT_DOUBLE_EQ(hs_plain, 64.5);

  Sim held("M4", Script{});
  held.run_for(61s);  // in the wait after HT (HT done at 60.5)
  held.in_.hold = true;
  const std::size_t records_before = held.records().size();
  const std::size_t commands_before = held.commands.size();
  held.run_for(2500ms);
  EXPECT_TRUE(held.fsm().holding());
  EXPECT_EQ(held.fsm().state(), states::kWaitResponse);
  EXPECT_EQ(held.records().size(), records_before) << "a held FSM writes no state or action";
  EXPECT_EQ(held.commands.size(), commands_before) << "a held FSM commands nothing";
  held.in_.hold = false;
  held.run_until_done();
  EXPECT_FALSE(held.fsm().holding());
  EXPECT_DOUBLE_EQ(held.t_of("action", "action", "HS"), hs_plain + 2.5);
  EXPECT_EQ(held.episode()["actions"], plain.episode()["actions"]);
}

TEST(FsmHold, AnActionTimeoutDoesNotCountTheHeldTime) {
  // RT's speech never completes: it ends on the 5 s action timeout, held or not.
  FsmParams p = test_params();
  Script never_speaks;
  never_speaks.speech = 1000s;
  never_speaks.situation = Situation::OFOV;
  Sim sim("M4", never_speaks, p);
  sim.run_until_done();
  const double rt_start = sim.t_of("action", "action", "RT");
  double rt_end = -1;
  for (const json& j : sim.records("action"))
    if (j["action"] == "RT" && j["phase"] == "end") rt_end = j["t"];
  EXPECT_NEAR(rt_end - rt_start, 5.0, 1e-9);

  Sim held("M4", never_speaks, p);
  held.run_for(from_seconds(rt_start + 1.0));
  held.in_.hold = true;
  held.run_for(3s);
  held.in_.hold = false;
  held.run_until_done();
  double held_end = -1;
  for (const json& j : held.records("action"))
    if (j["action"] == "RT" && j["phase"] == "end") held_end = j["t"];
  EXPECT_NEAR(held_end - rt_start, 8.0, 0.011);
  for (const json& j : held.records("action")) {
    if (j["action"] == "RT" && j["phase"] == "end") {
      EXPECT_EQ(j["reason"], "timeout");
    }
  }
}

TEST(FsmHold, ObservationIsNotHeld) {
  // The silent observation moves nothing; a device coming up at the start must not delay it.
  Sim sim("M1", Script{.respond_to = HT});
  sim.in_.hold = true;
  sim.run_for(61s);
  EXPECT_DOUBLE_EQ(sim.t_of("state", "to", "WAIT_SITUATION"), 60.0);
  EXPECT_TRUE(sim.fsm().holding());
  EXPECT_TRUE(sim.records("action").empty()) << "held in WAIT_SITUATION: no action yet";
  sim.in_.hold = false;
  sim.run_until_done();
  EXPECT_DOUBLE_EQ(sim.t_of("action", "action", "HT"), 61.0);
  EXPECT_EQ(sim.episode()["outcome"], "success");
}

TEST(FsmHold, TheLatencyDoesNotCountTheHeldTime) {
  Sim sim("M1", Script{.respond_to = HT, .latency = 3000ms});
  sim.run_for(60200ms);  // HT running (done at 60.5)
  sim.in_.hold = true;
  sim.run_for(1s);
  sim.in_.hold = false;
  sim.run_until_done();
  // The crossing came at 63.0 s, 3 s after HT's start; the latency counts only the time the
  // FSM was not held: 3 − 1 = 2 s.
  EXPECT_NEAR(sim.episode()["response_latency_s"].get<double>(), 2.0, 0.011);
}

}  // namespace
}  // namespace eyecontact
