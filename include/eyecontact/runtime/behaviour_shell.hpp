#pragma once
// The behaviour shell: what the central loop does with the SRM's situation, the body and head
// tracks, the FDM's gaze crossing and the PTU's state each tick. It feeds the eye-contact FSM
// (behaviour/fsm.hpp), turns its commands into PTU waypoints (behaviour/motion_plan.hpp), speech
// (output::Speaker) and eye commands (output::EyeDisplay), and feeds their completion back.
//
// Real time: the speaker and the eye display run on their own threads; say() and command() are
// wait-free hand-offs. Lockstep (--sim --fast): an utterance is synthesised while the loop waits
// (real time does not matter there) and completes after its audio duration on the session clock,
// so a seeded fast session is deterministic. No heap allocation in tick() in either mode except
// that synthesis.

#include <cstdint>
#include <memory>

#include "eyecontact/behaviour/fsm.hpp"
#include "eyecontact/behaviour/motion_plan.hpp"
#include "eyecontact/behaviour/srm.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/output/eye_animator.hpp"
#include "eyecontact/runtime/pipeline.hpp"

namespace eyecontact {

namespace output {
class Speaker;
class EyeDisplay;
struct UtteranceResult;
}  // namespace output

struct WorldSnapshot;

struct BehaviourPorts {
  output::Speaker* speaker = nullptr;  // null: RT actions end on the FSM's action timeout
  output::EyeDisplay* eyes = nullptr;  // null: no eyes (BLINK still runs its duration)
  bool lockstep = false;               // --sim --fast
};

class BehaviourShell {
 public:
  BehaviourShell(const Config& config, MethodSpec method, Channels& channels, RecordSink& records,
            BehaviourPorts ports, Nanos origin);
  ~BehaviourShell();

  // One loop tick, after the session has read its inputs.
  void tick(Nanos now, const WorldSnapshot& world, OperatorOverride op);

  const EyeContactFsm& fsm() const { return fsm_; }
  const MotionPlanner& planner() const { return planner_; }
  std::uint64_t ptu_commands_dropped() const { return ptu_dropped_; }
  // The operator console's copy of every eye command (console_feed.hpp), set before the loop.
  void console_eyes(LatestBox<output::EyeCommand>* box) { console_eyes_ = box; }

 private:
  void dispatch(const Command& c, Nanos now);
  void hold_head(const WorldSnapshot& world);
  void push_ptu(const PtuCommand& c);
  void poll_speech(Nanos now);
  void write_speech_record(Nanos now, const output::UtteranceResult& r);
  void publish_eyes(Nanos now, const WorldSnapshot& world);

  FsmParams params_;
  EyeContactFsm fsm_;
  std::string_view said_state_;  // the operator log's last state (names are static strings)
  MotionPlanner planner_;
  Channels& channels_;
  RecordSink& records_;
  BehaviourPorts ports_;
  Nanos origin_;
  std::uint32_t speech_done_seq_ = 0;
  // Lockstep speech: the utterance in progress completes at this session time.
  std::uint32_t pending_speech_seq_ = 0;
  Nanos pending_speech_end_{0};
  bool pending_speech_ = false;
  // The BLINK in progress (for the eye commands).
  std::uint32_t blink_seq_ = 0;
  double blink_duration_s_ = 0.0;
  Nanos blink_end_{0};
  Nanos blink_start_{0};
  std::uint64_t ptu_dropped_ = 0;
  bool halted_in_hold_ = false;  // a halt went to the PTU during this hold
  output::EyeAnimator lockstep_eyes_;  // the eyes as shown, in lockstep (no eye display there)
  std::unique_ptr<struct UtteranceScratch> scratch_;
  LatestBox<output::EyeCommand>* console_eyes_ = nullptr;
  // Looked up once: no registry lock on the tick (a state change logs a line).
  std::shared_ptr<spdlog::logger> fsm_log_;
};

}  // namespace eyecontact
