#include "eyecontact/tracking/scan_points.hpp"

#include <cmath>

namespace eyecontact {

LaserGeometry LaserGeometry::from(const BodyTrackerParams& p) {
  LaserGeometry g;
  g.pose = p.laser_pose;
  g.steps_per_rev = p.laser_steps_per_rev;
  g.front_step = p.laser_front_step;
  g.min_range_m = p.laser_min_range_m;
  g.max_range_m = p.laser_max_range_m;
  return g;
}

double LaserGeometry::rad_per_step() const { return 2.0 * kPi / steps_per_rev; }

double LaserGeometry::step_to_rad(int step) const {
  // URG-04LX: angle(step) = (step − AFRT)·2π/ARES, CCW seen from above (docs/protocols.md A8).
  return static_cast<double>(step - front_step) * rad_per_step();
}

int LaserGeometry::step_of(const Eigen::Vector2d& p_room) const {
  const double bearing_room = std::atan2(p_room.y() - pose.y_m, p_room.x() - pose.x_m);
  const double bearing_laser = wrap_angle(bearing_room - pose.yaw_rad);
  return static_cast<int>(std::lround(bearing_laser / rad_per_step())) + front_step;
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
  const double c = std::cos(laser.pose.yaw_rad);
  const double s = std::sin(laser.pose.yaw_rad);
  out.origin_m = laser.pose.position();
  {
    const double half = 0.5 * laser.rad_per_step();
    const double lo = laser.pose.yaw_rad + laser.step_to_rad(out.first_step) - half;
    const double hi = laser.pose.yaw_rad + laser.step_to_rad(out.last_step) + half;
    out.sector_lo_dir = {std::cos(lo), std::sin(lo)};
    out.sector_hi_dir = {std::cos(hi), std::sin(hi)};
    out.sector_reflex = hi - lo > kPi;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int step = static_cast<int>(scan.first_step) + static_cast<int>(i);
    const double r_m = 0.001 * scan.ranges_mm[i];
    if (r_m < laser.min_range_m) {  // 0..19 mm: the sensor's error codes (A8), not distances
      ++out.dropped_error_codes;
      continue;
    }
    if (r_m > laser.max_range_m) {
      ++out.dropped_far;
      continue;
    }
    out.range_by_step_m[step] = static_cast<float>(r_m);
    if (r_m > tracking_distance_m) {  // paper Table 1: people are tracked up to 3 m
      ++out.dropped_far;
      continue;
    }
    const double a = laser.step_to_rad(step);
    const double lx = r_m * std::cos(a);
    const double ly = r_m * std::sin(a);
    out.room_m[out.count] = {laser.pose.x_m + c * lx - s * ly, laser.pose.y_m + s * lx + c * ly};
    out.step[out.count] = static_cast<std::uint16_t>(step);
    out.index_by_step[step] = static_cast<std::int16_t>(out.count);
    ++out.count;
  }
}

}  // namespace eyecontact
