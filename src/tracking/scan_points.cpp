#include "eyecontact/tracking/scan_points.hpp"

#include <cmath>

namespace eyecontact {

LaserGeometry::LaserGeometry(const Pose2& pose, int steps_per_rev, int front_step,
                             double min_range_m, double max_range_m)
    : pose_(pose),
      steps_per_rev_(steps_per_rev),
      front_step_(front_step),
      min_range_m_(min_range_m),
      max_range_m_(max_range_m) {
  for (std::size_t s = 0; s < LaserScan::kMaxSteps; ++s) {
    const double a = pose_.yaw_rad + step_to_rad(static_cast<int>(s));
    dir_x_[s] = std::cos(a);
    dir_y_[s] = std::sin(a);
  }
}

LaserGeometry LaserGeometry::from(const BodyTrackerParams& p) {
  return LaserGeometry(p.laser_pose, p.laser_steps_per_rev, p.laser_front_step,
                       p.laser_min_range_m, p.laser_max_range_m);
}

double LaserGeometry::rad_per_step() const { return 2.0 * kPi / steps_per_rev_; }

double LaserGeometry::step_to_rad(int step) const {
  // URG-04LX: angle(step) = (step − AFRT)·2π/ARES, CCW seen from above (docs/protocols.md A8).
  return static_cast<double>(step - front_step_) * rad_per_step();
}

int LaserGeometry::step_of(const Eigen::Vector2d& p_room) const {
  const double bearing_room = std::atan2(p_room.y() - pose_.y_m, p_room.x() - pose_.x_m);
  const double bearing_laser = wrap_angle(bearing_room - pose_.yaw_rad);
  return static_cast<int>(std::lround(bearing_laser / rad_per_step())) + front_step_;
}

void scan_to_points(const LaserScan& scan, const LaserGeometry& laser, double tracking_distance_m,
                    ScanPoints& out) {
  out.count = 0;
  out.dropped_error_codes = 0;
  out.dropped_far = 0;
  out.range_by_step_m.fill(0.0F);
  out.index_by_step.fill(-1);
  const std::size_t n = std::min<std::size_t>(scan.count, LaserScan::kMaxSteps - scan.first_step);
  out.first_step = scan.first_step;
  out.last_step = static_cast<int>(scan.first_step) + static_cast<int>(n) - 1;
  const Pose2& pose = laser.pose();
  out.origin_m = pose.position();
  {
    const double half = 0.5 * laser.rad_per_step();
    const double lo = pose.yaw_rad + laser.step_to_rad(out.first_step) - half;
    const double hi = pose.yaw_rad + laser.step_to_rad(out.last_step) + half;
    out.sector_lo_dir = {std::cos(lo), std::sin(lo)};
    out.sector_hi_dir = {std::cos(hi), std::sin(hi)};
    out.sector_reflex = hi - lo > kPi;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int step = static_cast<int>(scan.first_step) + static_cast<int>(i);
    const double r_m = 0.001 * scan.ranges_mm[i];
    if (r_m < laser.min_range_m()) {  // 0..19 mm: the sensor's error codes (A8), not distances
      ++out.dropped_error_codes;
      if (scan.ranges_mm[i] == 0) out.range_by_step_m[step] = ScanPoints::kNothingM;
      continue;
    }
    if (r_m > laser.max_range_m()) {
      ++out.dropped_far;
      out.range_by_step_m[step] = ScanPoints::kNothingM;
      continue;
    }
    out.range_by_step_m[step] = static_cast<float>(r_m);
    if (r_m > tracking_distance_m) {  // paper Table 1: people are tracked up to 3 m
      ++out.dropped_far;
      continue;
    }
    out.room_m[out.count] = {pose.x_m + r_m * laser.dir_x(step), pose.y_m + r_m * laser.dir_y(step)};
    out.step[out.count] = static_cast<std::uint16_t>(step);
    out.index_by_step[step] = static_cast<std::int16_t>(out.count);
    ++out.count;
  }
}

}  // namespace eyecontact
