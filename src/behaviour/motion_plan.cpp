#include "eyecontact/behaviour/motion_plan.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact {

void MotionPlanner::start(const Command& c) {
  const auto clamp_pan = [&](double pan) { return std::clamp(pan, p_.pan_min_rad, p_.pan_max_rad); };
  switch (c.kind) {
    case Command::Kind::kHeadTurn:
    case Command::Kind::kAway:
      pan_[0] = clamp_pan(c.pan_rad);
      count_ = 1;
      break;
    case Command::Kind::kHeadShake:
      pan_[0] = clamp_pan(c.pan_rad + c.amplitude_rad);
      pan_[1] = clamp_pan(c.pan_rad - c.amplitude_rad);
      pan_[2] = clamp_pan(c.pan_rad);
      count_ = 3;
      break;
    case Command::Kind::kSay:
    case Command::Kind::kBlink:
      return;
  }
  speed_rad_s_ = std::clamp(c.speed_rad_s, 0.0, p_.max_speed_rad_s);
  fsm_seq_ = c.seq;
  next_ = 0;
  in_flight_ = false;
  active_ = true;
  meter_started_ = false;
}

void MotionPlanner::hold(PtuCommand& halt) {
  if (active_ && in_flight_) {
    --next_;  // send the interrupted waypoint again on resume
    in_flight_ = false;
  }
  held_ = true;
  halt = PtuCommand{};
  halt.kind = PtuCommand::Kind::kHalt;
  halt.seq = next_ptu_seq_++;
}

bool MotionPlanner::tick(const PtuState* state, PtuCommand& out) {
  if (!active_ || held_) return false;
  if (in_flight_) {
    // Reached: the unit acknowledged this waypoint, has stopped, and is within tolerance (a
    // clamped or refused move stops elsewhere: after the ack and the stop it counts as reached
    // too, so the plan never hangs on an unreachable point).
    if (state == nullptr || !state->connected) return false;
    if (state->last_seq < ptu_seq_ || state->moving) return false;
    // Stopped away from the waypoint: the unit clamped it to its own limits. Counted (the loop
    // logs it); the ack and the stop still end the waypoint.
    if (std::abs(state->pan_rad - pan_[next_ - 1]) > p_.arrive_tolerance_rad) ++short_stops_;
    in_flight_ = false;
    if (next_ >= count_) {
      active_ = false;
      done_seq_ = fsm_seq_;
      return false;
    }
  }
  out = PtuCommand{};
  out.kind = PtuCommand::Kind::kMoveTo;
  out.seq = ptu_seq_ = next_ptu_seq_++;
  out.pan_rad = pan_[next_++];
  out.tilt_rad = 0.0;
  out.speed_rad_s = speed_rad_s_;
  if (!meter_started_) {
    out.start_meter = true;
    meter_seq_ = out.seq;
    meter_started_ = true;
  }
  in_flight_ = true;
  return true;
}

MotionPlanParams MotionPlanParams::from_config(const Config& c) {
  MotionPlanParams p;
  p.arrive_tolerance_rad = c.behaviour.arrive_tolerance_rad;
  return p;
}

}  // namespace eyecontact
