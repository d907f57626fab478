#pragma once
// ECM: the eye-contact state machine (paper §4.3, §6.4 and figure 6), one episode per
// session (paper §6.3). Deterministic: each tick takes plain inputs (FsmInput) and produces
// actuator commands (CommandList) and records (RecordSink); no threads, no clock reads, no I/O,
// no heap in tick() (fixed arrays, stack Records).
//
// States (each a small class in states.hpp, driven by the generic StateMachine):
//   IDLE → OBSERVE            first tick: the session starts
//   OBSERVE → WAIT_SITUATION  after observe_s (§6.3: no action in the first 60 s)
//   WAIT_SITUATION → ACT      a recognised situation other than UNKNOWN with a non-empty ladder
//                             and a target; the episode's situation and ladder are fixed here
//   ACT → WAIT_RESPONSE       the action completed (feedback, or action_timeout_s)
//   ACT/WAIT_RESPONSE → AWARE gaze crossing (FDM): the response to the current action
//   WAIT_RESPONSE → ACT       response_wait_s (4 s, §4.3 footnote 1) without a response and a
//                             next rung on the ladder
//   WAIT_RESPONSE → AWAY      ... and the ladder is exhausted: outcome failure
//   AWARE → AWAY              after awareness_s: BLINK for 3 s, or (M3) just wait 3 s (§6.4)
//   AWAY → DONE               the head is at the rest direction (§6.4b "turns its head in
//                             another direction")
//   DONE                      writes the `episode` record once the gaze has ended; terminal.
//
// Decisions the paper leaves open:
//  - The 4 s wait starts when the action has completed (§4.3 "waits about 4 seconds after each
//    attempt"); a crossing while the action is still running is a response too.
//  - A response is the crossing *level*, not its onset: in CFOV the person already looks toward
//    the robot, but the forehead camera sees the face only once the robot faces them, so the
//    ladder runs as in every situation (HT first) and the crossing after HT is its response; a
//    crossing already present when an action starts counts at once, latency 0.
//  - response_latency_s runs from the start of the responded action to the crossing; gaze_time_s
//    from the crossing to the first tick the FDM loses the face (§6.5.1 "gazing time").
//  - Operator abort: ends the running action, turns AWAY and logs outcome "aborted" (excluded
//    from success ratios); before an episode it just ends in DONE. Force-next: skips the rest of
//    the running action / wait to the next rung (or to failure); in OBSERVE it ends the
//    observation early; elsewhere it is ignored.

//
// Records written (events.jsonl, docs/daemon.md; `t` = FsmInput::now in seconds):
//   state   {from, to}                               every transition, between the old state's
//                                                    exit and the new state's enter
//   action  {action, phase:"start", seq, …}          HT/AWAY: pan_deg, speed_deg_s;
//                                                    HS: pan_deg (centre), amplitude_deg,
//                                                    speed_deg_s; RT: text; BLINK: duration_s
//   action  {action, phase:"end", reason, seq}       reason: done | timeout | response | forced
//                                                    | abort
//   gaze    {crossing}                               each change of FsmInput::gaze_crossing
//   episode {outcome, method, situation, actions[], response_action, response_latency_s,
//            gaze_time_s, gaze_censored}             once, in DONE; outcome success | failure |
//                                                    aborted; the response fields are null
//                                                    without a response

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "eyecontact/behaviour/commands.hpp"
#include "eyecontact/behaviour/motion_plan.hpp"
#include "eyecontact/behaviour/method_table.hpp"
#include "eyecontact/behaviour/state_machine.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/record_sink.hpp"

namespace eyecontact {

// The FSM's parameters. Those the config sets take their defaults from it (core/config.hpp is
// the one place a default lives); from_config() is the one mapping. Table 1's limits are the
// MotionPlanParams constants.
struct FsmParams {
  double observe_s = SessionConfig{}.observe_s;                  // §6.3: silent tracking first
  double response_wait_s = BehaviourConfig{}.response_wait_s;    // §4.3: about 4 s an attempt
  double action_timeout_s = BehaviourConfig{}.action_timeout_s;  // no completion feedback: ends
  double ht_speed_rad_s = BehaviourConfig{}.ht_speed_rad_s;      // §4.3: HT at 120°/s
  double hs_amplitude_rad = BehaviourConfig{}.hs_amplitude_rad;  // §4.3: HS ±30°
  double hs_speed_rad_s = BehaviourConfig{}.hs_speed_rad_s;      // §4.3: HS at 240°/s
  double away_speed_rad_s = BehaviourConfig{}.away_speed_rad_s;
  double rest_pan_rad = BehaviourConfig{}.rest_pan_rad;  // AWAY target, relative to pan zero
  double blink_s = EyesConfig{}.blink_duration_s;        // BLINK used as a ladder action
  std::string reference_term = SpeechConfig{}.text;      // §4.3 RT
  // Table 1 limits; no command leaves them, whatever a plan says.
  double pan_min_rad = kTable1PanMinRad;
  double pan_max_rad = kTable1PanMaxRad;
  double max_speed_rad_s = kTable1MaxSpeedRadS;
  Pose2 robot_head = FramesConfig{}.robot_head;  // pan axis; yaw = pan zero (frames.robot_head)
  // DONE waits at most this long for the face to be lost before writing the episode (the gaze
  // time is then cut there and marked gaze_censored).
  double gaze_end_timeout_s = BehaviourConfig{}.gaze_end_timeout_s;

  static FsmParams from_config(const Config& c);
  bool operator==(const FsmParams&) const = default;
};

enum class OperatorOverride : std::uint8_t { kNone, kAbort, kForceNext };

struct FsmInput {
  Nanos now{0};                                 // session clock
  Situation situation = Situation::UNKNOWN;     // recognised (SRM)
  bool target_present = false;
  double target_x_m = 0.0, target_y_m = 0.0;    // room frame: head if visible, else body
  bool gaze_crossing = false;                   // FDM: "a face looks at me"
  double pan_rad = 0.0;                         // measured pan (HS is centred here)
  std::uint32_t motion_done_seq = 0;  // last HT/HS/AWAY command seq the PTU has completed
  // The PTU feedback's measure of a head action (PtuMeter): `seq` is the HT/HS/AWAY command it
  // measures (0 = none). Written into the action's `end` record.
  struct MotionMeasure {
    std::uint32_t seq = 0;
    std::uint32_t samples = 0;
    double peak_speed_rad_s = 0.0;
    double swing_rad = 0.0;
  } motion;
  std::uint32_t speech_done_seq = 0;  // last RT command seq whose utterance has finished
  OperatorOverride op = OperatorOverride::kNone;
  // A device the episode needs is down or has just had a fault (devices/fault_monitor.hpp):
  // from WAIT_SITUATION on, the states do not run and their timers stand still; when the hold
  // ends they carry on where they were (the held time counts toward no wait, timeout or
  // latency). IDLE, OBSERVE and DONE run on: they move nothing.
  bool hold = false;
};

enum class Outcome : std::uint8_t { kNone, kSuccess, kFailure, kAborted };
std::string_view to_string(Outcome o);

// Pan (rad, relative to the head's pan zero) that points the head at a room point, clamped.
double pan_toward(const FsmParams& p, double x_m, double y_m);

// Everything the states share: inputs of this tick, outputs, the episode so far.
class EcContext {
 public:
  static constexpr std::size_t kMaxActions = 8;  // method_table.cpp limits ladders to 8

  EcContext(const FsmParams& p, const MethodSpec& m, RecordSink& s)
      : params(p), method(m), sink(s) {}

  const FsmParams& params;
  const MethodSpec& method;
  RecordSink& sink;
  FsmInput in;
  CommandList out;

  struct Episode {
    bool started = false;
    bool written = false;
    Situation situation = Situation::UNKNOWN;
    const std::vector<Action>* ladder = nullptr;
    std::size_t next_rung = 0;
    std::array<Action, kMaxActions + 2> actions{};  // attention actions, in order
    std::size_t action_count = 0;
    Outcome outcome = Outcome::kNone;
    bool responded = false;
    Action response_action = Action::HT;
    Nanos response_latency{0};
    Nanos gaze_start{0};
    bool gaze_ended = false;
    Nanos gaze_end{0};
  } episode;

  // The running action (ACT, AWARE's BLINK, AWAY).
  struct Running {
    bool active = false;
    Action action = Action::HT;
    std::uint32_t seq = 0;
    Nanos start{0};
    double pan_rad = 0.0;
    double speed_rad_s = 0.0;
  } running;

  Nanos state_entered{0};  // set by the FSM on every transition
  std::string_view end_reason = "done";  // why the running action ends (its `end` record)
  bool have_target = false;              // the last target position seen
  double target_x_m = 0.0, target_y_m = 0.0;

  enum class Progress : std::uint8_t { kRunning, kCompleted, kTimedOut };

  // Helpers for the states.
  void begin_episode();
  void start_action(Action a, double duration_s);
  void end_action(std::string_view reason);
  Progress action_progress() const;  // feedback for the running action, or timeout/duration
  // Consumes a force-next of this tick (so a run-to-completion chain applies it once).
  bool take_force_next();
  void respond();                 // the crossing answers the running/last action
  // After a failed wait (or force-next): "ACT" for the next rung, or failure and "AWAY".
  std::string_view next_rung_or_failure();
  void write_episode();
  double t_s() const { return to_seconds(in.now); }
  Nanos in_state() const { return in.now - state_entered; }

 private:
  std::uint32_t next_seq_ = 0;
  double running_duration_s_ = 0.0;
};

class EyeContactFsm final : private TransitionObserver {
 public:
  // `method` is copied; the FSM owns it. Allocates here only.
  EyeContactFsm(FsmParams params, MethodSpec method, RecordSink& sink);
  ~EyeContactFsm() override;

  // One 30 Hz tick: records the gaze change, applies an operator override, runs the states.
  // The commands of this tick are valid until the next call.
  const CommandList& tick(const FsmInput& input);

  std::string_view state() const { return machine_.current(); }
  // The episode has been written (or the session ended without one) and the FSM is idle.
  bool done() const;
  // The states stand still for FsmInput::hold.
  bool holding() const { return holding_; }
  const EcContext::Episode& episode() const { return ctx_.episode; }
  // The running action (ACT, AWARE's BLINK, AWAY), for the operator console.
  const EcContext::Running& running() const { return ctx_.running; }

 private:
  void on_transition(std::string_view from, std::string_view to) override;

  FsmParams params_;
  MethodSpec method_;
  EcContext ctx_;
  StateMachine<EcContext> machine_;
  bool started_ = false;
  bool last_crossing_ = false;
  bool holding_ = false;
  Nanos hold_start_{0};
};

}  // namespace eyecontact
