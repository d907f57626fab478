#include "eyecontact/behaviour/states.hpp"

#include <memory>

namespace eyecontact::states {

std::string_view Idle::tick(EcContext&) { return kObserve; }

// §6.3: "the MR did not perform any action during first 60 s of the interaction".
std::string_view Observe::tick(EcContext& ctx) {
  if (ctx.take_force_next()) return kWaitSituation;
  if (ctx.in_state() >= from_seconds(ctx.params.observe_s)) return kWaitSituation;
  return {};
}

// Situation recognition (paper §4.2): UNKNOWN starts no action. A situation whose ladder is empty
// (a situation-adaptive method may choose not to act there) keeps waiting.
std::string_view WaitSituation::tick(EcContext& ctx) {
  if (ctx.in.hold) return {};  // a device is out: no episode starts (reached from OBSERVE)
  if (ctx.in.situation == Situation::UNKNOWN || !ctx.in.target_present) return {};
  if (ctx.method.ladder(ctx.in.situation).empty()) return {};
  ctx.begin_episode();
  return kAct;
}

void Act::enter(EcContext& ctx) {
  EcContext::Episode& e = ctx.episode;
  const Action a = (*e.ladder)[e.next_rung++];
  if (e.action_count < e.actions.size()) e.actions[e.action_count++] = a;
  ctx.start_action(a, ctx.params.blink_s);
}

std::string_view Act::tick(EcContext& ctx) {
  if (ctx.take_force_next()) {
    ctx.end_reason = "forced";
    return ctx.next_rung_or_failure();
  }
  if (ctx.in.gaze_crossing) {  // a response while the action still runs
    ctx.respond();
    ctx.end_reason = "response";
    return kAware;
  }
  switch (ctx.action_progress()) {
    case EcContext::Progress::kRunning:
      return {};
    case EcContext::Progress::kCompleted:
      ctx.end_reason = "done";
      return kWaitResponse;
    case EcContext::Progress::kTimedOut:
      ctx.end_reason = "timeout";
      return kWaitResponse;
  }
  return {};
}

void Act::exit(EcContext& ctx) { ctx.end_action(ctx.end_reason); }

// §4.3: "the robot waits about 4 seconds after each attempt for the TH to respond".
std::string_view WaitResponse::tick(EcContext& ctx) {
  if (ctx.take_force_next()) return ctx.next_rung_or_failure();
  if (ctx.in.gaze_crossing) {
    ctx.respond();
    return kAware;
  }
  if (ctx.in_state() >= from_seconds(ctx.params.response_wait_s)) return ctx.next_rung_or_failure();
  return {};
}

// §6.4: blink "about 3s" (M1, M2, M4), or "waits about 3s but does not display any eye blinking
// action" (M3).
void Aware::enter(EcContext& ctx) {
  if (ctx.method.awareness == Awareness::BLINK) ctx.start_action(Action::BLINK, ctx.method.awareness_s);
  ctx.end_reason = "done";
}

std::string_view Aware::tick(EcContext& ctx) {
  if (ctx.in_state() >= from_seconds(ctx.method.awareness_s)) return kAway;
  return {};
}

void Aware::exit(EcContext& ctx) {
  if (ctx.running.active) ctx.end_action(ctx.end_reason);
}

// §6.4(b): "the robot turns its head in another direction" at the end of every episode.
void Away::enter(EcContext& ctx) {
  ctx.start_action(Action::AWAY, 0.0);
  ctx.end_reason = "done";
}

std::string_view Away::tick(EcContext& ctx) {
  switch (ctx.action_progress()) {
    case EcContext::Progress::kRunning:
      return {};
    case EcContext::Progress::kCompleted:
      ctx.end_reason = "done";
      return kDone;
    case EcContext::Progress::kTimedOut:
      ctx.end_reason = "timeout";
      return kDone;
  }
  return {};
}

void Away::exit(EcContext& ctx) { ctx.end_action(ctx.end_reason); }

// The episode record needs the gaze time, which ends when the face is lost (§6.5.1); a failure or
// an abort has none to wait for.
std::string_view Done::tick(EcContext& ctx) {
  EcContext::Episode& e = ctx.episode;
  if (!e.started || e.written) return {};
  if (e.outcome != Outcome::kSuccess || e.gaze_ended ||
      ctx.in_state() >= from_seconds(ctx.params.gaze_end_timeout_s)) {
    ctx.write_episode();
  }
  return {};
}

void add_eye_contact_states(StateMachine<EcContext>& machine) {
  machine.add(std::make_unique<Idle>());
  machine.add(std::make_unique<Observe>());
  machine.add(std::make_unique<WaitSituation>());
  machine.add(std::make_unique<Act>());
  machine.add(std::make_unique<WaitResponse>());
  machine.add(std::make_unique<Aware>());
  machine.add(std::make_unique<Away>());
  machine.add(std::make_unique<Done>());
}

}  // namespace eyecontact::states
