#include "eyecontact/behaviour/fsm.hpp"

#include <algorithm>
#include <cmath>

#include "eyecontact/behaviour/states.hpp"

namespace eyecontact {

std::string_view to_string(Outcome o) {
  switch (o) {
    case Outcome::kNone: return "none";
    case Outcome::kSuccess: return "success";
    case Outcome::kFailure: return "failure";
    case Outcome::kAborted: return "aborted";
  }
  return "?";
}

namespace {
double clamp_pan(const FsmParams& p, double pan_rad) {
  return std::clamp(pan_rad, p.pan_min_rad, p.pan_max_rad);
}
double clamp_speed(const FsmParams& p, double speed_rad_s) {
  return std::clamp(speed_rad_s, 0.0, p.max_speed_rad_s);
}
}  // namespace

// HT geometry: the bearing from the pan axis to the target, relative to pan zero (the head
// pose's yaw; pan is counter-clockwise positive like the room frame, ptu/conversions.hpp).
double pan_toward(const FsmParams& p, double x_m, double y_m) {
  const double bearing = std::atan2(y_m - p.robot_head.y_m, x_m - p.robot_head.x_m);
  return clamp_pan(p, angle_diff(bearing, p.robot_head.yaw_rad));
}

// ---------------------------------------------------------------------------------------------
// EcContext

void EcContext::begin_episode() {
  episode = Episode{};
  episode.started = true;
  episode.situation = in.situation;
  episode.ladder = &method.ladder(in.situation);  // fixed for the episode (fsm.hpp)
}

void EcContext::start_action(Action a, double duration_s) {
  Command c;
  c.seq = ++next_seq_;
  Record r(t_s(), "action");
  r.field("action", to_string(a)).field("phase", "start");
  switch (a) {
    case Action::HT:
      c.kind = Command::Kind::kHeadTurn;
      c.pan_rad = have_target ? pan_toward(params, target_x_m, target_y_m) : clamp_pan(params, in.pan_rad);
      c.speed_rad_s = clamp_speed(params, params.ht_speed_rad_s);
      break;
    case Action::HS: {
      // ±amplitude around where the head faces now, kept inside the pan limits.
      c.kind = Command::Kind::kHeadShake;
      const double amp = std::min(params.hs_amplitude_rad,
                                  0.5 * (params.pan_max_rad - params.pan_min_rad));
      c.amplitude_rad = amp;
      c.pan_rad = std::clamp(in.pan_rad, params.pan_min_rad + amp, params.pan_max_rad - amp);
      c.speed_rad_s = clamp_speed(params, params.hs_speed_rad_s);
      break;
    }
    case Action::RT:
      c.kind = Command::Kind::kSay;
      c.text = params.reference_term;
      break;
    case Action::BLINK:
      c.kind = Command::Kind::kBlink;
      c.duration_s = duration_s;
      break;
    case Action::AWAY:
      c.kind = Command::Kind::kAway;
      c.pan_rad = clamp_pan(params, params.rest_pan_rad);
      c.speed_rad_s = clamp_speed(params, params.away_speed_rad_s);
      break;
  }
  switch (c.kind) {
    case Command::Kind::kHeadTurn:
    case Command::Kind::kAway:
      r.field("pan_deg", rad_to_deg(c.pan_rad), 2).field("speed_deg_s", rad_to_deg(c.speed_rad_s), 2);
      break;
    case Command::Kind::kHeadShake:
      r.field("pan_deg", rad_to_deg(c.pan_rad), 2)
          .field("amplitude_deg", rad_to_deg(c.amplitude_rad), 2)
          .field("speed_deg_s", rad_to_deg(c.speed_rad_s), 2);
      break;
    case Command::Kind::kSay:
      r.field("text", c.text);
      break;
    case Command::Kind::kBlink:
      r.field("duration_s", c.duration_s, 3);
      break;
  }
  r.field("seq", std::uint64_t{c.seq});
  out.push(c);
  sink.submit(r);

  running = Running{true, a, c.seq, in.now, c.pan_rad, c.speed_rad_s};
  running_duration_s_ = duration_s;
  end_reason = "done";
}

void EcContext::end_action(std::string_view reason) {
  if (!running.active) return;
  running.active = false;
  Record r(t_s(), "action");
  r.field("action", to_string(running.action)).field("phase", "end").field("reason", reason);
  r.field("seq", std::uint64_t{running.seq});
  if (running.action == Action::HT || running.action == Action::HS ||
      running.action == Action::AWAY) {
    // What the head did, from the PTU feedback; null when nothing measured this action (no PTU,
    // or the action ended before its first move was acknowledged).
    const FsmInput::MotionMeasure& m = in.motion;
    if (m.seq == running.seq && m.samples > 0) {
      r.field("peak_speed_deg_s", rad_to_deg(m.peak_speed_rad_s), 1)
          .field("swing_deg", rad_to_deg(m.swing_rad), 2)
          .field("feedback_samples", std::uint64_t{m.samples});
    } else {
      r.null_field("peak_speed_deg_s").null_field("swing_deg").field("feedback_samples",
                                                                      std::uint64_t{0});
    }
  }
  sink.submit(r);
}

EcContext::Progress EcContext::action_progress() const {
  const Nanos elapsed = in.now - running.start;
  switch (running.action) {
    case Action::HT:
    case Action::HS:
    case Action::AWAY:
      if (in.motion_done_seq >= running.seq) return Progress::kCompleted;
      break;
    case Action::RT:
      if (in.speech_done_seq >= running.seq) return Progress::kCompleted;
      break;
    case Action::BLINK:  // the FSM times the blink itself
      if (elapsed >= from_seconds(running_duration_s_)) return Progress::kCompleted;
      break;
  }
  if (elapsed >= from_seconds(params.action_timeout_s)) return Progress::kTimedOut;
  return Progress::kRunning;
}

bool EcContext::take_force_next() {
  if (in.op != OperatorOverride::kForceNext) return false;
  in.op = OperatorOverride::kNone;
  return true;
}

void EcContext::respond() {
  episode.responded = true;
  episode.outcome = Outcome::kSuccess;
  episode.response_action = running.action;
  episode.response_latency = in.now - running.start;
  episode.gaze_start = in.now;
}

std::string_view EcContext::next_rung_or_failure() {
  if (episode.next_rung < episode.ladder->size()) return states::kAct;
  episode.outcome = Outcome::kFailure;
  return states::kAway;
}

void EcContext::write_episode() {
  Episode& e = episode;
  e.written = true;
  Record r(t_s(), "episode");
  r.field("outcome", to_string(e.outcome))
      .field("method", std::string_view(method.name))
      .field("situation", to_string(e.situation));
  r.begin_array("actions");
  for (std::size_t i = 0; i < e.action_count; ++i) r.element(to_string(e.actions[i]));
  r.end_array();
  if (e.responded) {
    r.field("response_action", to_string(e.response_action))
        .field("response_latency_s", to_seconds(e.response_latency), 4);
    const Nanos end = e.gaze_ended ? e.gaze_end : in.now;
    r.field("gaze_time_s", to_seconds(end - e.gaze_start), 4).field("gaze_censored", !e.gaze_ended);
  } else {
    r.null_field("response_action").null_field("response_latency_s").null_field("gaze_time_s");
  }
  sink.submit(r);
}

// ---------------------------------------------------------------------------------------------
// EyeContactFsm

EyeContactFsm::EyeContactFsm(FsmParams params, MethodSpec method, RecordSink& sink)
    : params_(std::move(params)), method_(std::move(method)), ctx_(params_, method_, sink) {
  states::add_eye_contact_states(machine_);
  machine_.set_observer(this);
}

EyeContactFsm::~EyeContactFsm() = default;

const CommandList& EyeContactFsm::tick(const FsmInput& input) {
  ctx_.out.clear();
  ctx_.in = input;
  if (input.target_present) {
    ctx_.have_target = true;
    ctx_.target_x_m = input.target_x_m;
    ctx_.target_y_m = input.target_y_m;
  }
  if (!started_) {
    started_ = true;
    ctx_.state_entered = input.now;
    machine_.start(ctx_);
  }

  // The `gaze` record (docs/daemon.md): every change of the FDM's "a face looks at me".
  if (input.gaze_crossing != last_crossing_) {
    last_crossing_ = input.gaze_crossing;
    Record r(ctx_.t_s(), "gaze");
    r.field("crossing", input.gaze_crossing);
    ctx_.sink.submit(r);
  }
  EcContext::Episode& e = ctx_.episode;
  if (e.responded && !e.gaze_ended && !input.gaze_crossing) {
    e.gaze_ended = true;
    e.gaze_end = input.now;
  }

  if (input.op == OperatorOverride::kAbort) {
    ctx_.in.op = OperatorOverride::kNone;
    const std::string_view s = machine_.current();
    if (s == states::kAct || s == states::kWaitResponse || s == states::kAware) {
      e.outcome = Outcome::kAborted;
      ctx_.end_reason = "abort";
      machine_.force(ctx_, states::kAway);
    } else if (s == states::kIdle || s == states::kObserve || s == states::kWaitSituation) {
      machine_.force(ctx_, states::kDone);
    }
  }

  const std::string_view s = machine_.current();
  const bool holdable = s != states::kIdle && s != states::kObserve && s != states::kDone;
  if (input.hold && holdable) {
    if (!holding_) {
      holding_ = true;
      hold_start_ = input.now;
    }
    return ctx_.out;  // an abort of this tick has already turned AWAY; it runs after the hold
  }
  if (holding_) {
    // Resume: the timers carry on where they stood.
    holding_ = false;
    const Nanos held = input.now - hold_start_;
    ctx_.state_entered += held;
    ctx_.running.start += held;  // also after the action ended: the latency runs from it
  }
  machine_.tick(ctx_);
  return ctx_.out;
}

bool EyeContactFsm::done() const {
  return machine_.current() == states::kDone &&
         (!ctx_.episode.started || ctx_.episode.written);
}

void EyeContactFsm::on_transition(std::string_view from, std::string_view to) {
  ctx_.state_entered = ctx_.in.now;
  Record r(ctx_.t_s(), "state");
  r.field("from", from).field("to", to);
  ctx_.sink.submit(r);
}

FsmParams FsmParams::from_config(const Config& c) {
  FsmParams p;
  p.observe_s = c.session.observe_s;
  p.response_wait_s = c.behaviour.response_wait_s;
  p.action_timeout_s = c.behaviour.action_timeout_s;
  p.ht_speed_rad_s = c.behaviour.ht_speed_rad_s;
  p.hs_amplitude_rad = c.behaviour.hs_amplitude_rad;
  p.hs_speed_rad_s = c.behaviour.hs_speed_rad_s;
  p.away_speed_rad_s = c.behaviour.away_speed_rad_s;
  p.rest_pan_rad = c.behaviour.rest_pan_rad;
  p.blink_s = c.output.eyes.blink_duration_s;
  p.reference_term = c.output.speech.text;
  p.robot_head = c.frames.robot_head;
  p.gaze_end_timeout_s = c.behaviour.gaze_end_timeout_s;
  return p;
}

}  // namespace eyecontact
