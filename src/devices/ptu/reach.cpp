#include "eyecontact/devices/ptu/reach.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact::ptu {

double peak_speed_pos_s(double travel_pos, double speed_pos_s, double base_pos_s,
                        double accel_pos_s2) {
  const double v = std::max(speed_pos_s, 0.0);
  const double vb = std::clamp(base_pos_s, 0.0, v);  // a base above the speed starts at the speed
  const double a = std::max(accel_pos_s2, 1e-6);
  const double l = std::abs(travel_pos);
  if (l <= 0.0) return 0.0;
  // Up from vb and down to vb again: (v² − vb²)/a of travel (motion.cpp, AxisMotion::move_to).
  if ((v * v - vb * vb) / a <= l) return v;
  return std::sqrt(a * l + vb * vb);
}

MotionReach reach(const AxisDynamics& axis, const MotionCheck& check) {
  MotionReach r;
  r.name = check.name;
  r.speed_rad_s = check.speed_rad_s;
  r.travel_rad = std::abs(check.travel_rad);
  const double rad_per_pos = axis.scale.rad_per_pos;
  if (!(rad_per_pos > 0.0)) return r;  // nothing known about the unit
  // PS is a whole number of positions/s within PL..PU (the driver clamps the same way).
  const double want = std::round(check.speed_rad_s / rad_per_pos);
  const double lo = std::max<double>(axis.lower_speed_pos_s, 1.0);
  const double hi = std::max<double>(axis.upper_speed_pos_s, lo);
  const double cmd = std::clamp(want, lo, hi);
  const double vb = std::clamp<double>(axis.base_speed_pos_s, 0.0, cmd);
  const double a = std::max<double>(axis.accel_pos_s2, 1e-6);
  const double range_pos = static_cast<double>(axis.max_pos) - static_cast<double>(axis.min_pos);
  r.commanded_rad_s = cmd * rad_per_pos;
  r.ramp_travel_rad = (cmd * cmd - vb * vb) / a * rad_per_pos;
  r.max_travel_rad = std::max(0.0, range_pos) * rad_per_pos;
  const double travel_pos = r.travel_rad / rad_per_pos;
  r.peak_rad_s = (r.travel_rad > 0.0
                      ? peak_speed_pos_s(std::min(travel_pos, range_pos), cmd, vb, a)
                      : cmd) *
                 rad_per_pos;
  r.reachable = r.peak_rad_s >= check.speed_rad_s * (1.0 - kReachTolerance) &&
                r.travel_rad <= r.max_travel_rad;
  return r;
}

std::string describe(const MotionReach& r, const AxisDynamics& axis) {
  const double k = axis.scale.rad_per_pos;
  std::string s = r.travel_rad > 0.0
                      ? fmt::format("{} {:.1f}°/s over {:.1f}°: reaches {:.1f}°/s", r.name,
                                    rad_to_deg(r.speed_rad_s), rad_to_deg(r.travel_rad),
                                    rad_to_deg(r.peak_rad_s))
                      : fmt::format("{} {:.1f}°/s: reaches {:.1f}°/s on turns of {:.1f}° or more",
                                    r.name, rad_to_deg(r.speed_rad_s), rad_to_deg(r.peak_rad_s),
                                    rad_to_deg(r.ramp_travel_rad));
  if (r.travel_rad > r.max_travel_rad)
    s += fmt::format("; the swing exceeds the pan range of {:.1f}°", rad_to_deg(r.max_travel_rad));
  s += fmt::format(" (PU {} pos/s = {:.1f}°/s, PB {} pos/s = {:.1f}°/s, PA {} pos/s² = {:.0f}°/s²)",
                   axis.upper_speed_pos_s, rad_to_deg(axis.upper_speed_pos_s * k),
                   axis.base_speed_pos_s, rad_to_deg(axis.base_speed_pos_s * k), axis.accel_pos_s2,
                   rad_to_deg(axis.accel_pos_s2 * k));
  return s;
}

}  // namespace eyecontact::ptu
