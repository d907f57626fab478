// Positions ↔ radians from the reported resolution (docs/protocols.md B7).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/ptu/conversions.hpp"
#include "eyecontact/devices/ptu/protocol.hpp"

namespace eyecontact::ptu {
namespace {

TEST(PtuConversions, ArcsecondsPerPositionToRadians) {
  const auto s = AxisScale::from_arcsec_per_pos(kD46ResolutionArcsecPerPos);
  EXPECT_NEAR(s.rad_per_pos, 185.1428 / 3600.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(rad_to_deg(s.rad_per_pos), 0.0514285, 1e-7);  // B7
  // The example unit's pan range, ±3090 positions ≈ ±158.9° (B7).
  EXPECT_NEAR(rad_to_deg(s.to_rad(kD46PanMaxPos)), 158.9, 0.05);
  EXPECT_NEAR(rad_to_deg(s.to_rad(kD46TiltMinPos)), -46.6, 0.05);
}

TEST(PtuConversions, PositivePanIsLeftIsPositiveYaw) {
  // B7/D46-15: PO1500 moves 1500 positions to the left; the room frame turns left for +yaw.
  const auto s = AxisScale::from_arcsec_per_pos(kD46ResolutionArcsecPerPos);
  EXPECT_GT(s.to_rad(1500), 0.0);
  EXPECT_EQ(s.to_pos(deg_to_rad(30.0)), std::lround(30.0 / (185.1428 / 3600.0)));
  EXPECT_GT(s.to_pos(deg_to_rad(30.0)), 0);
}

TEST(PtuConversions, RoundTripAndSaturation) {
  const auto s = AxisScale::from_arcsec_per_pos(46.2857);
  for (const std::int32_t p : {-3090, -1, 0, 1, 604, 12345}) EXPECT_EQ(s.to_pos(s.to_rad(p)), p);
  EXPECT_EQ(s.to_pos(1e12), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(s.to_pos(-1e12), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(s.to_pos(std::nan("")), 0);
  EXPECT_EQ(AxisScale{}.to_pos(1.0), 0);  // an unqueried (zero) scale does not divide by zero
}

}  // namespace
}  // namespace eyecontact::ptu
