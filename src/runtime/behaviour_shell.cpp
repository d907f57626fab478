#include "eyecontact/runtime/behaviour_shell.hpp"

#include <cmath>
#include <thread>
#include <vector>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/output/eye_display.hpp"
#include "eyecontact/output/speaker.hpp"
#include "eyecontact/runtime/session.hpp"

namespace eyecontact {

using namespace std::chrono_literals;

namespace {
// A gaze crossing or a head older than this is not "now".
constexpr Nanos kFreshGaze = 500ms;
// Lockstep: how long the loop waits for the synthesis of one utterance.
constexpr Nanos kLockstepSpeechWait = 5s;
// The WAV's name in the session folder (records never name machine paths).
std::string_view file_name(std::string_view path) {
  const auto slash = path.rfind('/');
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}
}  // namespace

// Scratch of one utterance result (big fixed buffers; kept off the loop's stack).
struct UtteranceScratch {
  output::UtteranceResult result;
};

BehaviourShell::BehaviourShell(const Config& config, MethodSpec method, Channels& channels,
                     RecordSink& records, BehaviourPorts ports, Nanos origin)
    : params_(FsmParams::from_config(config)),
      fsm_(params_, std::move(method), records),
      planner_(MotionPlanParams::from_config(config)),
      channels_(channels),
      records_(records),
      ports_(ports),
      origin_(origin),
      lockstep_eyes_(output::BlinkParams{config.output.eyes.blink_rate_hz,
                                         config.output.eyes.blink_duration_s}),
      scratch_(std::make_unique<UtteranceScratch>()),
      fsm_log_(logging::get("fsm")) {}

BehaviourShell::~BehaviourShell() = default;

void BehaviourShell::tick(Nanos now, const WorldSnapshot& world, OperatorOverride op) {
  poll_speech(now);
  FsmInput in;
  in.now = now - origin_;  // the FSM and its records speak session time
  if (world.situation) in.situation = world.situation->recognised;
  // The target: the head when it is seen, else the target body (bodies[0]).
  if (world.head && world.head->visible && now - world.head->stamp < kFreshGaze) {
    in.target_present = true;
    in.target_x_m = world.head->x_m;
    in.target_y_m = world.head->y_m;
  } else if (world.bodies && world.bodies->count > 0) {
    in.target_present = true;
    in.target_x_m = world.bodies->bodies[0].pose.x_m;
    in.target_y_m = world.bodies->bodies[0].pose.y_m;
  }
  in.gaze_crossing = world.gaze && world.gaze->crossing && now - world.gaze->stamp < kFreshGaze;
  if (world.ptu) in.pan_rad = world.ptu->pan_rad;
  in.motion_done_seq = planner_.done_seq();
  if (world.ptu && planner_.meter_seq() != 0 && world.ptu->meter.seq == planner_.meter_seq()) {
    in.motion.seq = planner_.plan_seq();
    in.motion.samples = world.ptu->meter.samples;
    in.motion.peak_speed_rad_s = world.ptu->meter.peak_speed_rad_s;
    in.motion.swing_rad = world.ptu->meter.swing_rad();
  }
  in.speech_done_seq = speech_done_seq_;
  in.op = op;
  in.hold = world.hold;
  for (const Command& c : fsm_.tick(in)) dispatch(c, now);
  if (const std::string_view state = fsm_.state(); state != said_state_) {
    // A handful a session; the record has each transition with its time.
    fsm_log_->info("{} → {}", said_state_.empty() ? "start" : said_state_, state);
    said_state_ = state;
  }
  hold_head(world);
  PtuCommand out;
  if (planner_.tick(world.ptu ? &*world.ptu : nullptr, out)) push_ptu(out);
  publish_eyes(now, world);
}

void BehaviourShell::hold_head(const WorldSnapshot& world) {
  // A fault: stop the head. A PTU fault halts a connected unit once per hold even when it stands
  // still (its state is in doubt); after that only a moving head is halted again. A unit that
  // comes back after a lost line is halted by its driver. The plan carries on after the hold.
  const bool ptu_up = world.ptu && world.ptu->connected;
  const bool moving = planner_.moving() || (ptu_up && world.ptu->moving);
  if ((world.hold && !planner_.held()) || world.ptu_fault) {
    PtuCommand halt;
    planner_.hold(halt);
    if (ptu_up && (moving || (world.ptu_fault && !halted_in_hold_))) {
      push_ptu(halt);
      halted_in_hold_ = true;
    }
  }
  if (!world.hold && planner_.held()) {
    planner_.resume();
    halted_in_hold_ = false;
  }
}

void BehaviourShell::push_ptu(const PtuCommand& c) {
  if (channels_.ptu_commands.try_push(c)) {
    channels_.ptu_bell.ring();
  } else {
    ++ptu_dropped_;
  }
}

void BehaviourShell::dispatch(const Command& c, Nanos now) {
  switch (c.kind) {
    case Command::Kind::kHeadTurn:
    case Command::Kind::kHeadShake:
    case Command::Kind::kAway:
      planner_.start(c);
      return;
    case Command::Kind::kSay:
      if (ports_.speaker == nullptr) return;  // ends on the action timeout
      if (!ports_.speaker->say(c.text, c.seq)) {
        logging::get("speech")->warn("RT #{} not queued (speaker busy)", c.seq);
        return;
      }
      if (ports_.lockstep) {
        // Wait for the synthesis here: the session clock stands still meanwhile.
        output::UtteranceResult& r = scratch_->result;
        bool got = false;
        for (Nanos waited{0}; !got && waited < kLockstepSpeechWait; waited += 1ms) {
          got = ports_.speaker->poll(r);
          if (!got) std::this_thread::sleep_for(1ms);
        }
        if (got && r.seq == c.seq) {
          pending_speech_ = true;
          pending_speech_seq_ = c.seq;
          pending_speech_end_ = now + from_seconds(r.duration_s);
          write_speech_record(now, r);
          // The audio it made sounds from now for its duration (none when synthesis failed).
          if (r.ok) channels_.speech_heard.publish(SpeechHeard{now, true, c.seq});
        }
      }
      return;
    case Command::Kind::kBlink:
      blink_seq_ = c.seq;
      blink_duration_s_ = c.duration_s;
      blink_start_ = now;
      blink_end_ = now + from_seconds(c.duration_s);
      return;
  }
}

void BehaviourShell::write_speech_record(Nanos now, const output::UtteranceResult& r) {
  Record rec(to_seconds(now - origin_), "speech");
  rec.field("seq", std::uint64_t{r.seq})
      .field("text", r.text.view())
      .field("wav", file_name(r.wav_path.view()))
      .field("duration_s", r.duration_s, 3)
      .field("played", r.played)
      .field("ok", r.ok);
  if (!r.ok) rec.field("error", r.error.view());
  records_.submit(rec);
}

void BehaviourShell::poll_speech(Nanos now) {
  if (ports_.speaker == nullptr) return;
  if (ports_.lockstep) {
    if (pending_speech_ && now >= pending_speech_end_) {
      speech_done_seq_ = pending_speech_seq_;
      pending_speech_ = false;
      channels_.speech_heard.publish(SpeechHeard{now, false, pending_speech_seq_});
    }
    return;
  }
  output::UtteranceResult& r = scratch_->result;
  while (ports_.speaker->poll(r)) {
    speech_done_seq_ = r.seq;
    write_speech_record(now, r);
  }
}

void BehaviourShell::publish_eyes(Nanos now, const WorldSnapshot& world) {
  if (ports_.eyes == nullptr && !ports_.lockstep) return;
  output::EyeCommand e;
  // The irises look toward the target: its bearing from the head minus where the head points.
  if (world.bodies && world.bodies->count > 0) {
    const Pose2& h = params_.robot_head;
    const double pan = world.ptu ? world.ptu->pan_rad : 0.0;
    const double bearing = std::atan2(world.bodies->bodies[0].pose.y_m - h.y_m,
                                      world.bodies->bodies[0].pose.x_m - h.x_m);
    e.gaze_pan_rad = angle_diff(bearing, h.yaw_rad + pan);
  }
  e.blink = blink_seq_ != 0 && now < blink_end_;
  e.blink_seq = blink_seq_;
  e.blink_duration_s = blink_duration_s_;
  e.stamp = blink_start_;
  if (console_eyes_ != nullptr) console_eyes_->publish(e);  // the console draws the same eyes
  if (ports_.eyes != nullptr) {
    ports_.eyes->command(e);
    return;
  }
  // Lockstep has no eye display: the frame it would show now, from the display's own animator.
  lockstep_eyes_.apply(e);
  channels_.eyes_shown.publish(EyesShown{now, lockstep_eyes_.pose_at(now).closure});
}

}  // namespace eyecontact
