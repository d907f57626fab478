#pragma once
// Geometry of the room frame, the one convention of the project: ground plane, x forward from the laser, y left,
// z up, angles counter-clockwise. Radians everywhere inside; degrees only where config, logs and
// records meet people (deg_to_rad / rad_to_deg are called at those edges only).

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace eyecontact {

constexpr double kPi = std::numbers::pi;

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double rad) {
  if (rad > -kPi && rad <= kPi) return rad;  // the common case, and what remainder() returns
  double a = std::remainder(rad, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Smallest signed difference a - b, in (-pi, pi].
inline double angle_diff(double a_rad, double b_rad) { return wrap_angle(a_rad - b_rad); }

// A pose on the ground plane: position (m) and heading (rad, CCW from the room's x axis).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  bool operator==(const Pose2&) const = default;
  Eigen::Vector2d position() const { return {x_m, y_m}; }
  Eigen::Isometry2d isometry() const {
    Eigen::Isometry2d t = Eigen::Isometry2d::Identity();
    t.translate(position());
    t.rotate(yaw_rad);
    return t;
  }
  // Maps a point given in this pose's own frame into the parent (room) frame.
  Eigen::Vector2d to_parent(const Eigen::Vector2d& p) const { return isometry() * p; }
  // Heading of a direction given in this frame, expressed in the parent frame.
  double heading_to_parent(double local_rad) const { return wrap_angle(local_rad + yaw_rad); }
};

// A pose in 3D: position (m) and orientation as yaw (about z), pitch (about the rotated y, positive
// nose up), roll (about the rotated x). Stored as an Eigen isometry; yaw/pitch/roll are how people
// and config speak of it.
struct Pose3 {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();

  static Pose3 from_ypr(const Eigen::Vector3d& position_m, double yaw_rad, double pitch_rad,
                        double roll_rad) {
    Pose3 p;
    // Pitch is positive "looking up"; with x forward and z up that is a negative rotation about y.
    p.transform = Eigen::Translation3d(position_m) *
                  Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX());
    return p;
  }
  Eigen::Vector3d position() const { return transform.translation(); }
  // The pose's forward (x) axis in the parent frame.
  Eigen::Vector3d forward() const { return transform.linear() * Eigen::Vector3d::UnitX(); }
  // Yaw and pitch of the forward axis (roll does not move it).
  double yaw_rad() const {
    const Eigen::Vector3d f = forward();
    return std::atan2(f.y(), f.x());
  }
  double pitch_rad() const {
    const Eigen::Vector3d f = forward();
    return std::atan2(f.z(), std::hypot(f.x(), f.y()));
  }
  Pose3 operator*(const Pose3& child) const { return Pose3{transform * child.transform}; }
};

// Yaw and pitch (rad) of a direction vector in the room frame.
inline double direction_yaw_rad(const Eigen::Vector3d& d) { return std::atan2(d.y(), d.x()); }
inline double direction_pitch_rad(const Eigen::Vector3d& d) {
  return std::atan2(d.z(), std::hypot(d.x(), d.y()));
}

}  // namespace eyecontact
