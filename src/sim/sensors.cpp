#include "eyecontact/sim/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact::sim {

HeadSensorParams HeadSensorParams::from_config(const Config& c) {
  HeadSensorParams p;
  p.noise_rad = c.sim.head_tracker.noise_rad;
  p.noise_correlation_s = c.sim.head_tracker.noise_correlation_s;
  p.position_noise_m = c.sim.head_tracker.position_noise_m;
  p.seed = c.sim.seed;
  return p;
}

HeadSensor::HeadSensor(const SimRoom& room, const HeadSensorParams& params)
    : room_(room), params_(params), rng_(stream_seed(params.seed, Stream::kHeadTracker)) {}

// One step of a stationary first-order Gauss–Markov process with standard deviation sigma:
// e ← ρ·e + √(1−ρ²)·σ·n. Always one normal draw, so the stream does not depend on visibility.
double HeadSensor::advance(double& error, double sigma, double rho) {
  const double n = rng_.normal();
  error = rho * error + std::sqrt(1.0 - rho * rho) * sigma * n;
  return error;
}

HeadObservation HeadSensor::observe(const ParticipantState& truth, Nanos stamp, double dt_s) {
  // The first frame starts the process in its stationary distribution (ρ = 0).
  double rho = 0.0;
  if (started_ && params_.noise_correlation_s > 0.0)
    rho = std::exp(-std::max(0.0, dt_s) / params_.noise_correlation_s);
  started_ = true;
  for (double& e : angle_error_) advance(e, params_.noise_rad, rho);
  for (double& e : position_error_) advance(e, params_.position_noise_m, rho);

  HeadObservation o;
  o.stamp = stamp;
  const Eigen::Vector3d head = truth.head_position();
  const double to_camera = room_.yaw_to_camera_rad(head, truth.head_yaw_rad);
  o.visible = room_.head_visible_to_camera(head, truth.head_yaw_rad);
  if (!o.visible) return o;
  o.x_m = head.x() + position_error_[0];
  o.y_m = head.y() + position_error_[1];
  o.z_m = head.z() + position_error_[2];
  o.yaw_rad = wrap_angle(truth.head_yaw_rad + angle_error_[0]);
  o.pitch_rad = truth.head_pitch_rad + angle_error_[1];
  o.roll_rad = angle_error_[2];  // the virtual participant holds the head upright
  // A tracker is surest of a face that looks at it; half as sure at the edge of its range.
  const double lost = room_.params().lost_beyond_rad;
  o.confidence = std::clamp(1.0 - 0.5 * std::abs(to_camera) / lost, 0.0, 1.0);
  return o;
}

FdmModelParams FdmModelParams::from_config(const Config& c) {
  FdmModelParams p;
  p.hfov_rad = c.vision.fdm.hfov_rad;
  p.max_yaw_rad = c.vision.fdm.max_yaw_rad;
  p.max_pitch_rad = c.vision.fdm.max_pitch_rad;
  p.forehead_camera = c.frames.forehead_camera;
  return p;
}

Pose2 FdmModel::forehead_camera_pose(double pan_rad) const {
  const Pose2& base = room_.params().robot_head;
  const Pose2 pan_frame{base.x_m, base.y_m, wrap_angle(base.yaw_rad + pan_rad)};
  const Eigen::Vector2d p = pan_frame.to_parent(params_.forehead_camera.position());
  return {p.x(), p.y(), pan_frame.heading_to_parent(params_.forehead_camera.yaw_rad)};
}

bool FdmModel::frontal_face(const ParticipantState& truth, double pan_rad) const {
  if (!truth.looking_at_robot) return false;
  const Pose2 cam = forehead_camera_pose(pan_rad);
  const Eigen::Vector3d cam_pos(cam.x_m, cam.y_m, room_.params().robot_head_height_m);
  const Eigen::Vector3d head = truth.head_position();
  // The face inside the forehead camera's horizontal view…
  const Direction to_head = SimRoom::direction(cam_pos, head);
  if (std::abs(angle_diff(to_head.yaw_rad, cam.yaw_rad)) > params_.hfov_rad / 2) return false;
  // … and frontal to it: the head's facing relative to the line of sight to the camera.
  const Direction to_cam = SimRoom::direction(head, cam_pos);
  const double sight_yaw = angle_diff(truth.head_yaw_rad, to_cam.yaw_rad);
  const double sight_pitch = truth.head_pitch_rad - to_cam.pitch_rad;
  return std::abs(sight_yaw) <= params_.max_yaw_rad && std::abs(sight_pitch) <= params_.max_pitch_rad;
}

LaserSceneParams LaserSceneParams::from_config(const Config& c) {
  LaserSceneParams p;
  p.laser = c.frames.laser;
  p.shoulder_semi_axis_m = c.body.shoulder_semi_axis_m;
  p.depth_semi_axis_m = c.body.depth_semi_axis_m;
  return p;
}

scip::SceneEllipse participant_ellipse(const ParticipantState& truth, const LaserSceneParams& p) {
  const Eigen::Vector2d c = p.laser.isometry().inverse() * truth.body.position();
  scip::SceneEllipse e;
  e.x_m = c.x();
  e.y_m = c.y();
  // The a axis runs across the shoulders, 90° from the direction the body faces.
  e.theta_rad = wrap_angle(truth.body.yaw_rad - p.laser.yaw_rad + kPi / 2);
  e.a_m = p.shoulder_semi_axis_m;
  e.b_m = p.depth_semi_axis_m;
  return e;
}

std::size_t scene_people(const ParticipantState& truth, const LaserSceneParams& p,
                         std::span<scip::SceneEllipse> out) {
  if (out.empty()) return 0;
  out[0] = participant_ellipse(truth, p);
  return 1;
}

}  // namespace eyecontact::sim
