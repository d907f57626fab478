// What a head motion can reach on a unit (ptu/reach.hpp), against the model's own motion profile
// and the figures of the PTU-D46-17 in its two step modes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/ptu/motion.hpp"
#include "eyecontact/devices/ptu/reach.hpp"

namespace eyecontact::ptu {
namespace {

using namespace std::chrono_literals;

AxisDynamics dynamics(const AxisParams& p) {
  return {AxisScale::from_arcsec_per_pos(p.resolution_arcsec_per_pos),
          p.min_pos,
          p.max_pos,
          p.lower_speed_pos_s,
          p.upper_speed_pos_s,
          p.base_speed_pos_s,
          p.accel_pos_s2};
}

// The highest speed AxisMotion (the emulator's profile) reaches on a move, sampled every 0.1 ms.
double profile_peak_pos_s(double travel_pos, const MotionLimits& m) {
  AxisMotion motion;
  motion.move_to(travel_pos, m, Nanos{0});
  double peak = 0.0;
  for (Nanos t{0}; t <= motion.end_time(); t += 100us)
    peak = std::max(peak, std::abs(motion.velocity_at(t)));
  return peak;
}

TEST(PtuReach, PeakSpeedAgreesWithTheMotionProfile) {
  for (const double travel : {50.0, 583.0, 1166.0, 3000.0}) {
    for (const MotionLimits m : {MotionLimits{2333, 1000, 2000}, MotionLimits{2902, 0, 19444},
                                 MotionLimits{1167, 1000, 19444}, MotionLimits{500, 800, 2000}}) {
      EXPECT_NEAR(peak_speed_pos_s(travel, m.speed_pos_s, m.base_pos_s, m.accel_pos_s2),
                  profile_peak_pos_s(travel, m), 0.5)
          << "travel " << travel << " speed " << m.speed_pos_s << " base " << m.base_pos_s
          << " accel " << m.accel_pos_s2;
    }
  }
}

// The paper's HS (±30° at 240°/s) on the factory unit: the emulated sessions' 92°/s.
TEST(PtuReach, HalfStepFactoryUnitCannotShakeAt240) {
  const AxisDynamics d = dynamics(d46_17_axis(Axis::kPan, StepMode::kHalf));
  const MotionReach r = reach(d, {"HS", deg_to_rad(240.0), deg_to_rad(60.0)});
  EXPECT_FALSE(r.reachable);
  EXPECT_NEAR(rad_to_deg(r.commanded_rad_s), 149.2, 0.1);  // PU 2902 pos/s
  // sqrt(PA·L + PB²) = sqrt(2000·1166.6 + 1000²) pos/s
  EXPECT_NEAR(rad_to_deg(r.peak_rad_s), std::sqrt(2000.0 * 1166.6 + 1e6) * 185.1428 / 3600.0, 0.1);
  EXPECT_NEAR(rad_to_deg(r.peak_rad_s), 93.9, 0.1);
  EXPECT_NEAR(rad_to_deg(r.travel_rad), 60.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.max_travel_rad), 317.8, 0.1);
  const std::string text = describe(r, d);
  EXPECT_NE(text.find("HS 240.0°/s over 60.0°: reaches 93.9°/s"), std::string::npos) << text;
  EXPECT_NE(text.find("PU 2902 pos/s = 149.2°/s"), std::string::npos) << text;
  // HT at 120°/s is within PU: reached, on turns long enough for the ramps.
  const MotionReach ht = reach(d, {"HT", deg_to_rad(120.0), 0.0});
  EXPECT_TRUE(ht.reachable);
  EXPECT_NEAR(rad_to_deg(ht.peak_rad_s), 120.0, 0.05);
  EXPECT_NEAR(ht.ramp_travel_rad, (2333.0 * 2333.0 - 1e6) / 2000.0 * d.scale.rad_per_pos, 1e-9);
}

TEST(PtuReach, FullStepUnitWithAFastRampShakesAt240) {
  AxisParams p = d46_17_axis(Axis::kPan, StepMode::kFull);
  EXPECT_NEAR(p.resolution_arcsec_per_pos, 370.2856, 1e-3);
  EXPECT_EQ(p.max_pos, 1545);
  const AxisDynamics factory = dynamics(p);
  EXPECT_FALSE(reach(factory, {"HS", deg_to_rad(240.0), deg_to_rad(60.0)}).reachable);
  p.accel_pos_s2 = static_cast<std::int32_t>(std::lround(2000.0 * 3600.0 / 370.2856));
  const MotionReach r = reach(dynamics(p), {"HS", deg_to_rad(240.0), deg_to_rad(60.0)});
  EXPECT_TRUE(r.reachable);
  EXPECT_NEAR(rad_to_deg(r.peak_rad_s), 240.0, 0.1);
  EXPECT_LT(rad_to_deg(r.ramp_travel_rad), 30.0);  // room to cruise in the 60° swing
}

TEST(PtuReach, LowUpperBoundAndOversizedSwingAreUnreachable) {
  AxisParams p = d46_17_axis(Axis::kPan, StepMode::kFull);
  p.upper_speed_pos_s = 1000;
  p.accel_pos_s2 = 100000;
  const MotionReach slow = reach(dynamics(p), {"HT", deg_to_rad(120.0), 0.0});
  EXPECT_FALSE(slow.reachable);
  EXPECT_NEAR(rad_to_deg(slow.peak_rad_s), 1000.0 * 370.2856 / 3600.0, 0.01);
  p.upper_speed_pos_s = 2902;
  const MotionReach wide = reach(dynamics(p), {"HS", deg_to_rad(100.0), deg_to_rad(330.0)});
  EXPECT_FALSE(wide.reachable);  // beyond the ±158.9° range
  EXPECT_NE(describe(wide, dynamics(p)).find("exceeds the pan range"), std::string::npos);
  // Nothing known about the unit (no resolution): nothing is reachable, nothing divides by 0.
  EXPECT_FALSE(reach(AxisDynamics{}, {"HT", 1.0, 0.0}).reachable);
}

}  // namespace
}  // namespace eyecontact::ptu
