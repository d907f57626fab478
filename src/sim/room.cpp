#include "eyecontact/sim/room.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact::sim {

SimRoomParams SimRoomParams::from_config(const Config& c) {
  SimRoomParams p;
  p.seat = c.sim.person;
  p.eye_height_m = c.sim.participant.eye_height_m;
  p.head_turn_max_rad = c.sim.participant.head_turn_max_rad;
  p.robot_head = c.frames.robot_head;
  p.robot_head_height_m = c.frames.robot_head_height_m;
  p.static_head = c.sim.static_head;
  p.camera = c.frames.camera;
  p.camera_height_m = c.frames.camera_height_m;
  p.camera_hfov_rad = c.vision.camera.hfov_rad;
  p.lost_beyond_rad = c.sim.head_tracker.lost_beyond_rad;
  p.painting_distance_m = c.sim.paintings.distance_m;
  p.painting_height_m = c.sim.paintings.height_m;
  p.painting_bearing_rad = c.sim.paintings.bearing_rad;
  p.srm = SrmParams::from_config(c);  // the sim's situations are the daemon's
  return p;
}

SimRoom::SimRoom(const SimRoomParams& params) : params_(params) {
  params_.srm.robot_head = params_.robot_head;
  params_.srm.robot_head_height_m = params_.robot_head_height_m;
  const Eigen::Vector3d head = seated_head_position();
  for (std::size_t i = 0; i < kPaintings; ++i) {
    Painting& p = paintings_[i];
    p.number = static_cast<int>(i) + 1;
    p.bearing_rad = params_.painting_bearing_rad[i];
    const double yaw = params_.seat.yaw_rad + p.bearing_rad;
    p.position_m = Eigen::Vector3d(head.x() + params_.painting_distance_m * std::cos(yaw),
                                   head.y() + params_.painting_distance_m * std::sin(yaw),
                                   params_.painting_height_m);
    p.posture = posture_toward(p.position_m);
    const Pose2 body{params_.seat.x_m, params_.seat.y_m, p.posture.body_yaw_rad};
    p.situation = srm_situation(body, p.posture.head_yaw_rad, p.posture.head_pitch_rad);
    p.field_of_view = field_of_view(head, p.posture.head_yaw_rad);
    if (p.situation != Situation::UNKNOWN) {
      const auto s = static_cast<std::size_t>(p.situation);
      groups_[s][group_sizes_[s]++] = i;
    }
  }
}

std::span<const std::size_t> SimRoom::painting_group(Situation s) const {
  if (s == Situation::UNKNOWN) return {};
  const auto i = static_cast<std::size_t>(s);
  return {groups_[i].data(), group_sizes_[i]};
}

Eigen::Vector3d SimRoom::head_position(const Pose2& body) const {
  return {body.x_m, body.y_m, params_.eye_height_m};
}
Eigen::Vector3d SimRoom::seated_head_position() const { return head_position(params_.seat); }
Eigen::Vector3d SimRoom::robot_head_position() const {
  return {params_.robot_head.x_m, params_.robot_head.y_m, params_.robot_head_height_m};
}
Eigen::Vector3d SimRoom::static_head_position() const {
  return {params_.static_head.x_m, params_.static_head.y_m, params_.robot_head_height_m};
}
Eigen::Vector3d SimRoom::camera_position() const {
  return {params_.camera.x_m, params_.camera.y_m, params_.camera_height_m};
}

Direction SimRoom::direction(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d d = to - from;
  return {direction_yaw_rad(d), direction_pitch_rad(d)};
}
Direction SimRoom::direction_to_painting(const Eigen::Vector3d& head, std::size_t index) const {
  return direction(head, paintings_[index].position_m);
}
Direction SimRoom::direction_to_robot(const Eigen::Vector3d& head) const {
  return direction(head, robot_head_position());
}
Direction SimRoom::direction_to_static_head(const Eigen::Vector3d& head) const {
  return direction(head, static_head_position());
}

double SimRoom::seat_relative(double room_yaw_rad) const {
  return angle_diff(room_yaw_rad, params_.seat.yaw_rad);
}

Posture SimRoom::posture_toward(const Eigen::Vector3d& target) const {
  const Direction d = direction(seated_head_position(), target);
  const double rel = seat_relative(d.yaw_rad);
  const double h = params_.head_turn_max_rad;
  const double body_rel = rel - std::clamp(rel, -h, h);
  return {wrap_angle(params_.seat.yaw_rad + body_rel), d.yaw_rad, d.pitch_rad};
}

double SimRoom::alpha_rad(const Eigen::Vector3d& head, double head_yaw_rad) const {
  return angle_diff(head_yaw_rad, direction_to_robot(head).yaw_rad);
}
double SimRoom::beta_rad(const Eigen::Vector3d& head, double head_pitch_rad) const {
  return head_pitch_rad - direction_to_robot(head).pitch_rad;
}
double SimRoom::theta_rad(const Pose2& body) const {
  const double bearing =
      std::atan2(params_.robot_head.y_m - body.y_m, params_.robot_head.x_m - body.x_m);
  return angle_diff(body.yaw_rad, bearing);
}

Situation SimRoom::field_of_view(const Eigen::Vector3d& head, double head_yaw_rad) const {
  const double a = std::abs(alpha_rad(head, head_yaw_rad));
  if (a <= params_.srm.cfov_alpha_max_rad) return Situation::CFOV;
  if (a <= params_.srm.npfov_alpha_max_rad) return Situation::NPFOV;
  if (a <= params_.srm.fpfov_alpha_max_rad) return Situation::FPFOV;
  return Situation::OFOV;
}

double SimRoom::yaw_to_camera_rad(const Eigen::Vector3d& head, double head_yaw_rad) const {
  return angle_diff(head_yaw_rad, direction(head, camera_position()).yaw_rad);
}

bool SimRoom::head_visible_to_camera(const Eigen::Vector3d& head, double head_yaw_rad) const {
  const double in_image =
      angle_diff(direction(camera_position(), head).yaw_rad, params_.camera.yaw_rad);
  if (std::abs(in_image) > params_.camera_hfov_rad / 2) return false;
  return std::abs(yaw_to_camera_rad(head, head_yaw_rad)) <= params_.lost_beyond_rad;
}

Situation SimRoom::srm_situation(const Pose2& body, double head_yaw_rad,
                                 double head_pitch_rad) const {
  const Eigen::Vector3d head = head_position(body);
  SituationInputs in;
  in.body_present = true;
  in.theta_rad = theta_rad(body);
  in.head_visible = head_visible_to_camera(head, head_yaw_rad);
  if (in.head_visible) {
    in.alpha_rad = alpha_rad(head, head_yaw_rad);
    in.beta_rad = beta_rad(head, head_pitch_rad);
  }
  in.person = true;
  return classify_situation(in, params_.srm);
}

double SimRoom::robot_head_yaw_rad(double pan_rad) const {
  return wrap_angle(params_.robot_head.yaw_rad + pan_rad);
}

bool SimRoom::robot_faces(const Eigen::Vector3d& head, double robot_head_yaw_rad,
                          double tolerance_rad) const {
  const double to_head = direction(robot_head_position(), head).yaw_rad;
  return std::abs(angle_diff(robot_head_yaw_rad, to_head)) <= tolerance_rad;
}

}  // namespace eyecontact::sim
