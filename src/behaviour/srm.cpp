#include "eyecontact/behaviour/srm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eyecontact {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool fresh(Nanos stamp, Nanos now, double timeout_s) {
  return to_seconds(now - stamp) <= timeout_s;  // a stamp ahead of now counts as fresh
}
}  // namespace

Situation classify_situation(const SituationInputs& in, const SrmParams& p) {
  if (!in.person) return Situation::UNKNOWN;
  if (in.head_visible && std::abs(in.beta_rad) <= p.beta_max_rad) {
    const double a = std::abs(in.alpha_rad);
    if (a <= p.cfov_alpha_max_rad) return Situation::CFOV;
    if (a <= p.npfov_alpha_max_rad) return Situation::NPFOV;
    if (a <= p.fpfov_alpha_max_rad) return Situation::FPFOV;
  }
  if (!in.head_visible) return Situation::OFOV;
  // |θ| ≤ π always (wrapped); the rule's upper bound 180° is the wrap itself.
  if (in.body_present && std::abs(in.theta_rad) > p.ofov_theta_min_rad) return Situation::OFOV;
  return Situation::UNKNOWN;
}

Srm::Srm(SrmParams params) : params_(params) {}

void Srm::on_bodies(const BodySet& bodies) {
  bodies_ = bodies;
  have_bodies_ = true;
}

void Srm::on_head(const HeadObservation& head) {
  head_ = head;
  have_head_ = true;
}

// The target keeps its id while the tracker keeps it; otherwise the most confident body (the
// paper studies one target person; a second tracked person must not steal the episode).
void Srm::select_target() {
  const std::size_t n = std::min<std::size_t>(bodies_.count, BodySet::kMaxBodies);
  if (has_target_) {
    for (std::size_t i = 0; i < n; ++i) {
      if (bodies_.bodies[i].id == target_id_) {
        target_ = bodies_.bodies[i];
        return;
      }
    }
  }
  has_target_ = false;
  double best = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (bodies_.bodies[i].confidence > best) {
      best = bodies_.bodies[i].confidence;
      target_ = bodies_.bodies[i];
      target_id_ = target_.id;
      has_target_ = true;
    }
  }
}

SituationEstimate Srm::estimate(Nanos now) {
  SituationInputs in;
  SituationEstimate out;
  out.stamp = now;
  out.alpha_rad = out.beta_rad = out.theta_rad = kNaN;

  if (have_bodies_ && fresh(bodies_.stamp, now, params_.body_timeout_s)) {
    select_target();
  } else {
    has_target_ = false;
  }
  const Eigen::Vector3d robot(params_.robot_head.x_m, params_.robot_head.y_m,
                              params_.robot_head_height_m);
  if (has_target_) {
    in.body_present = true;
    const double bearing = std::atan2(robot.y() - target_.pose.y_m, robot.x() - target_.pose.x_m);
    in.theta_rad = angle_diff(target_.pose.yaw_rad, bearing);
    out.theta_rad = in.theta_rad;
  }
  if (have_head_ && head_.visible && fresh(head_.stamp, now, params_.head_timeout_s)) {
    in.head_visible = true;
    const Eigen::Vector3d to_robot = robot - Eigen::Vector3d(head_.x_m, head_.y_m, head_.z_m);
    in.alpha_rad = angle_diff(head_.yaw_rad, direction_yaw_rad(to_robot));
    in.beta_rad = head_.pitch_rad - direction_pitch_rad(to_robot);
    out.alpha_rad = in.alpha_rad;
    out.beta_rad = in.beta_rad;
  }
  in.person = in.body_present || in.head_visible;
  out.raw = classify_situation(in, params_);

  // Debouncing (§4.2 "remains 30 frames"): the recognised situation changes only once the same
  // raw class has held for debounce_frames consecutive frames.
  if (out.raw == candidate_) {
    if (candidate_frames_ < params_.debounce_frames) ++candidate_frames_;
  } else {
    candidate_ = out.raw;
    candidate_frames_ = 1;
  }
  changed_ = false;
  if (candidate_frames_ >= params_.debounce_frames && candidate_ != recognised_) {
    recognised_ = candidate_;
    changed_ = true;
  }
  out.recognised = recognised_;
  return out;
}

Record make_situation_record(const SituationEstimate& e) {
  Record r(to_seconds(e.stamp), "situation");
  r.field("situation", to_string(e.recognised))
      .field("alpha_deg", rad_to_deg(e.alpha_rad), 2)
      .field("beta_deg", rad_to_deg(e.beta_rad), 2)
      .field("theta_deg", rad_to_deg(e.theta_rad), 2);
  return r;
}

bool SituationRecorder::observe(const SituationEstimate& estimate, RecordSink& sink) {
  if (estimate.recognised == last_) return false;
  last_ = estimate.recognised;
  Record r = make_situation_record(estimate);
  sink.submit(r);
  return true;
}

SrmParams SrmParams::from_config(const Config& c) {
  SrmParams p;
  p.cfov_alpha_max_rad = c.srm.cfov_alpha_max_rad;
  p.npfov_alpha_max_rad = c.srm.npfov_alpha_max_rad;
  p.fpfov_alpha_max_rad = c.srm.fpfov_alpha_max_rad;
  p.beta_max_rad = c.srm.beta_max_rad;
  p.ofov_theta_min_rad = c.srm.ofov_theta_min_rad;
  p.debounce_frames = c.srm.debounce_frames;
  p.robot_head = c.frames.robot_head;
  p.robot_head_height_m = c.frames.robot_head_height_m;
  p.head_timeout_s = c.srm.head_timeout_s;
  p.body_timeout_s = c.srm.body_timeout_s;
  return p;
}

}  // namespace eyecontact
