#include "eyecontact/sim/participant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace eyecontact::sim {

std::string_view to_string(ParticipantPhase p) {
  switch (p) {
    case ParticipantPhase::kViewing: return "viewing";
    case ParticipantPhase::kLatency: return "latency";
    case ParticipantPhase::kTurning: return "turning";
    case ParticipantPhase::kGazing: return "gazing";
  }
  return "?";
}

ParticipantParams ParticipantParams::from_config(const Config& c) {
  ParticipantParams p;
  p.behaviour = c.sim.participant;
  p.response = c.sim.response;
  p.situation = c.sim.situation;
  p.seed = c.sim.seed;
  return p;
}

double ParticipantParams::probability(Action a, Situation fov) const {
  if (a == Action::AWAY || fov == Situation::UNKNOWN) return 0.0;
  return response.probability[static_cast<std::size_t>(a)][static_cast<std::size_t>(fov)];
}

namespace {
// Moves `value` toward `target` by at most `max_step`; exact on arrival.
double approach(double value, double target, double max_step) {
  const double d = target - value;
  if (std::abs(d) <= max_step) return target;
  return value + std::copysign(max_step, d);
}
}  // namespace

VirtualParticipant::VirtualParticipant(const SimRoom& room, const ParticipantParams& params)
    : room_(room),
      params_(params),
      rng_(stream_seed(params.seed, Stream::kParticipant)),
      group_(room.painting_group(params.situation)) {
  if (group_.empty()) {
    throw std::invalid_argument(
        "sim: no painting puts the moving robot head in " +
        std::string(to_string(params.situation)) +
        " of the participant; check sim.paintings, sim.person and frames.robot_head");
  }
  const Pose2& seat = room_.params().seat;
  state_.body = seat;
  // Start on a painting of the group, already looking at it: the scripted situation holds from
  // the first step.
  look_at_painting(group_[rng_.index(group_.size())]);
  head_rel_rad_ = target_head_rel_rad_;
  body_rel_rad_ = target_body_rel_rad_;
  pitch_rad_ = target_pitch_rad_;
  dwell_end_s_ = draw_dwell();
  update_derived();
}

double VirtualParticipant::draw_dwell() {
  const auto& b = params_.behaviour;
  return std::max(b.dwell_min_s, rng_.normal(b.dwell_mean_s, b.dwell_sd_s));
}
double VirtualParticipant::draw_latency() {
  const auto& b = params_.behaviour;
  const double lo = b.latency_min_s, hi = std::max(b.latency_min_s, b.latency_max_s);
  return std::clamp(rng_.normal(b.latency_mean_s, b.latency_sd_s), lo, hi);
}
double VirtualParticipant::draw_gaze(bool blink) {
  const auto& b = params_.behaviour;
  const double g = blink ? rng_.normal(b.gaze_blink_mean_s, b.gaze_blink_sd_s)
                         : rng_.normal(b.gaze_mean_s, b.gaze_sd_s);
  return std::max(0.05, g);  // a gaze lasts at least a couple of frames
}

void VirtualParticipant::look_at_painting(std::size_t index) {
  painting_index_ = index;
  const Posture& p = room_.painting(index).posture;
  state_.target = GazeTarget::kPainting;
  state_.painting = room_.painting(index).number;
  target_head_rel_rad_ = room_.seat_relative(p.head_yaw_rad);
  target_body_rel_rad_ = room_.seat_relative(p.body_yaw_rad);
  target_pitch_rad_ = p.head_pitch_rad;
  dwell_end_s_ = -1.0;
}

void VirtualParticipant::choose_next_painting() {
  std::size_t next = group_[0];
  if (group_.size() > 1) {
    // Another painting of the group, uniformly.
    std::size_t k = rng_.index(group_.size() - 1);
    for (std::size_t i = 0; i < group_.size(); ++i) {
      if (group_[i] == painting_index_) continue;
      if (k-- == 0) {
        next = group_[i];
        break;
      }
    }
  }
  look_at_painting(next);
}

void VirtualParticipant::on_onset(Action a) {
  if (state_.phase == ParticipantPhase::kGazing) {
    // The robot's awareness display: a blink during the gaze makes the person look longer
    // (Table 3: 2.51 s with blinks, 1.1 s without), measured from the start of the gaze.
    if (a == Action::BLINK && !state_.blinked_during_gaze) {
      state_.blinked_during_gaze = true;
      gaze_until_s_ = std::max(state_.t_s, state_.gaze_start_s + draw_gaze(true));
    }
    return;
  }
  if (state_.phase != ParticipantPhase::kViewing) return;  // already responding
  const double p = params_.probability(a, state_.field_of_view);
  const bool respond = rng_.bernoulli(p);
  state_.decided = true;
  state_.last_action = a;
  state_.last_will_respond = respond;
  ++state_.onsets;
  if (!respond) return;
  ++state_.responses;
  state_.phase = ParticipantPhase::kLatency;
  respond_at_s_ = state_.t_s + draw_latency();
}

void VirtualParticipant::move(double dt_s) {
  const auto& b = params_.behaviour;
  const double head_step = b.head_speed_rad_s * dt_s;
  head_rel_rad_ = approach(head_rel_rad_, target_head_rel_rad_, head_step);
  pitch_rad_ = approach(pitch_rad_, target_pitch_rad_, head_step);
  body_rel_rad_ = approach(body_rel_rad_, target_body_rel_rad_, b.body_speed_rad_s * dt_s);
  state_.on_target = head_rel_rad_ == target_head_rel_rad_ && pitch_rad_ == target_pitch_rad_;
}

const ParticipantState& VirtualParticipant::step(const ParticipantInput& in, double dt_s) {
  dt_s = std::max(0.0, dt_s);
  state_.t_s += dt_s;
  state_.decided = false;
  state_.robot_faces_participant = in.robot_faces_participant;

  // 1. Stimuli: onsets of the robot's actions this step, in ladder order.
  for (std::size_t i = 0; i < was_acting_.size(); ++i) {
    if (in.acting[i] && !was_acting_[i]) on_onset(static_cast<Action>(i));
    was_acting_[i] = in.acting[i];
  }

  // 2. Timers of the current phase.
  switch (state_.phase) {
    case ParticipantPhase::kViewing:
      if (dwell_end_s_ >= 0.0 && state_.t_s >= dwell_end_s_) choose_next_painting();
      break;
    case ParticipantPhase::kLatency:
      if (state_.t_s >= respond_at_s_) {
        const Posture p = room_.posture_toward(room_.robot_head_position());
        state_.target = GazeTarget::kRobot;
        target_head_rel_rad_ = room_.seat_relative(p.head_yaw_rad);
        target_body_rel_rad_ = room_.seat_relative(p.body_yaw_rad);
        target_pitch_rad_ = p.head_pitch_rad;
        state_.phase = ParticipantPhase::kTurning;
        state_.turn_start_s = state_.t_s;
      }
      break;
    case ParticipantPhase::kTurning:
      break;
    case ParticipantPhase::kGazing:
      if (state_.t_s >= gaze_until_s_) {
        state_.gaze_end_s = state_.t_s;
        state_.phase = ParticipantPhase::kViewing;
        choose_next_painting();
      }
      break;
  }

  // 3. Motion, then what arriving means.
  move(dt_s);
  if (state_.on_target) {
    if (state_.phase == ParticipantPhase::kViewing && dwell_end_s_ < 0.0) {
      dwell_end_s_ = state_.t_s + draw_dwell();
    } else if (state_.phase == ParticipantPhase::kTurning) {
      state_.phase = ParticipantPhase::kGazing;
      state_.gaze_start_s = state_.t_s;
      state_.blinked_during_gaze = false;
      gaze_until_s_ = state_.t_s + draw_gaze(false);
      // A robot already blinking when the gaze starts is seen at once.
      if (in.active(Action::BLINK)) {
        state_.blinked_during_gaze = true;
        gaze_until_s_ = state_.t_s + draw_gaze(true);
      }
    }
  }
  update_derived();
  return state_;
}

void VirtualParticipant::update_derived() {
  const Pose2& seat = room_.params().seat;
  state_.body.x_m = seat.x_m;
  state_.body.y_m = seat.y_m;
  state_.body.yaw_rad = wrap_angle(seat.yaw_rad + body_rel_rad_);
  state_.head_yaw_rad = wrap_angle(seat.yaw_rad + head_rel_rad_);
  state_.head_pitch_rad = pitch_rad_;
  const Eigen::Vector3d head = room_.head_position(state_.body);
  state_.head_x_m = head.x();
  state_.head_y_m = head.y();
  state_.head_z_m = head.z();
  state_.looking_at_robot = state_.phase == ParticipantPhase::kGazing;
  state_.field_of_view = room_.field_of_view(head, state_.head_yaw_rad);
  state_.alpha_rad = room_.alpha_rad(head, state_.head_yaw_rad);
  state_.beta_rad = room_.beta_rad(head, state_.head_pitch_rad);
  state_.theta_rad = room_.theta_rad(state_.body);
}

Record make_truth_record(double t_s, const ParticipantState& s) {
  Record r(t_s, "truth");
  r.begin_object("head")
      .field("x", s.head_x_m, 3)
      .field("y", s.head_y_m, 3)
      .field("z", s.head_z_m, 3)
      .field("yaw_deg", rad_to_deg(s.head_yaw_rad), 2)
      .field("pitch_deg", rad_to_deg(s.head_pitch_rad), 2)
      .end_object();
  r.begin_object("body")
      .field("x", s.body.x_m, 3)
      .field("y", s.body.y_m, 3)
      .field("theta_deg", rad_to_deg(s.body.yaw_rad), 2)
      .end_object();
  if (s.target == GazeTarget::kRobot) {
    r.field("target", "robot");
  } else {
    const char names[] = {'P', static_cast<char>('0' + s.painting), '\0'};
    r.field("target", std::string_view(names, 2));
  }
  r.field("on_target", s.on_target)
      .field("looking_at_robot", s.looking_at_robot)
      .field("phase", to_string(s.phase))
      .field("field_of_view", to_string(s.field_of_view))
      .field("alpha_deg", rad_to_deg(s.alpha_rad), 2)
      .field("beta_deg", rad_to_deg(s.beta_rad), 2)
      .field("theta_deg", rad_to_deg(s.theta_rad), 2)
      .field("robot_faces", s.robot_faces_participant);
  return r;
}

}  // namespace eyecontact::sim
