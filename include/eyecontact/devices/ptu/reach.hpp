#pragma once
// What a configured head motion can reach on the unit at hand (the paper's HT is 120°/s, its HS
// ±30° at 240°/s, §4.3): from the pan axis' figures the unit reported at bring-up — resolution,
// speed bounds PL/PU, base speed PB, acceleration PA, limits PN/PX — and the trapezoidal profile
// a PTU-D46 moves by (motion.hpp). Pure functions; the driver evaluates them at each bring-up.

#include <cstdint>
#include <string>

#include "eyecontact/devices/ptu/conversions.hpp"

namespace eyecontact::ptu {

// One axis as the unit reported it (positions, positions/s, positions/s²).
struct AxisDynamics {
  AxisScale scale;
  std::int32_t min_pos = 0, max_pos = 0;            // PN / PX
  std::int32_t lower_speed_pos_s = 0;               // PL
  std::int32_t upper_speed_pos_s = 0;               // PU
  std::int32_t base_speed_pos_s = 0;                // PB (start/stop speed)
  std::int32_t accel_pos_s2 = 0;                    // PA
};

// A head motion to check: a turn (HT, AWAY: travel 0, any length) or a swing of a given travel
// (HS: twice its amplitude, from one side to the other).
struct MotionCheck {
  std::string name;
  double speed_rad_s = 0.0;  // as configured
  double travel_rad = 0.0;   // 0 = a turn
};

struct MotionReach {
  std::string name;
  double speed_rad_s = 0.0;        // configured
  double commanded_rad_s = 0.0;    // the speed PS is set to: within PL..PU, whole positions/s
  double peak_rad_s = 0.0;         // the most the profile reaches (a swing: over its travel)
  double ramp_travel_rad = 0.0;    // the shortest move that reaches commanded_rad_s
  double travel_rad = 0.0;         // configured travel (0 = a turn)
  double max_travel_rad = 0.0;     // the axis' range, PN..PX
  bool reachable = false;          // peak within kReachTolerance of the speed, travel in range
};

// Relative shortfall that still counts as reached (rounding to whole positions/s).
inline constexpr double kReachTolerance = 0.01;

// The peak speed of a move of `travel_pos` from rest (positions/s): the axis jumps to its base
// speed, accelerates at PA toward `speed_pos_s` and brakes back to the base speed at the target.
double peak_speed_pos_s(double travel_pos, double speed_pos_s, double base_pos_s,
                        double accel_pos_s2);

MotionReach reach(const AxisDynamics& axis, const MotionCheck& check);

// One line for the operator log: "HS 240.0°/s over 60.0°: reaches 149.2°/s (PU …)".
std::string describe(const MotionReach& r, const AxisDynamics& axis);

}  // namespace eyecontact::ptu
