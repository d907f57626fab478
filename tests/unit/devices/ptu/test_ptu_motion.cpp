// The trapezoidal axis profile against closed-form kinematics (docs/protocols.md B6, B9).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "eyecontact/devices/ptu/motion.hpp"

namespace eyecontact::ptu {
namespace {

using namespace std::chrono_literals;

constexpr Nanos kStep = 1ms;

double secs(Nanos t) { return to_seconds(t); }

TEST(PtuMotion, TrapezoidFromRestWithoutBaseSpeed) {
  // 1000 pos at 1000 pos/s, 2000 pos/s²: 0.5 s ramp (250 pos), 0.5 s cruise (500), 0.5 s ramp.
  AxisMotion m;
  m.move_to(1000.0, MotionLimits{1000.0, 0.0, 2000.0}, 0s);
  EXPECT_NEAR(secs(m.end_time()), 1.5, secs(kStep));
  EXPECT_NEAR(m.position_at(500ms), 250.0, 1e-6);
  EXPECT_NEAR(m.velocity_at(500ms), 1000.0, 1e-6);
  EXPECT_NEAR(m.position_at(1000ms), 750.0, 1e-6);
  EXPECT_NEAR(m.position_at(250ms), 0.5 * 2000.0 * 0.25 * 0.25, 1e-6);
  EXPECT_DOUBLE_EQ(m.position_at(2s), 1000.0);
  EXPECT_FALSE(m.moving_at(1501ms));
  EXPECT_TRUE(m.moving_at(1499ms));
}

TEST(PtuMotion, BaseSpeedStartsWithoutRamp) {
  // The D46 default: base 1000 = desired 1000 → constant speed, 1000 pos in 1 s (D46-22).
  AxisMotion m;
  m.move_to(1000.0, MotionLimits{1000.0, 1000.0, 2000.0}, 0s);
  EXPECT_NEAR(secs(m.end_time()), 1.0, secs(kStep));
  EXPECT_NEAR(m.position_at(400ms), 400.0, 1e-6);
}

TEST(PtuMotion, TriangularProfileWhenTheCruiseSpeedIsNotReached) {
  // 1000 pos, base 1000, desired 2000, accel 2000: peak v² = 1000² + 2000·1000 → v = √3·1000;
  // total = 2·(peak − 1000)/2000.
  AxisMotion m;
  m.move_to(-1000.0, MotionLimits{2000.0, 1000.0, 2000.0}, 1s);
  const double peak = std::sqrt(3.0) * 1000.0;
  const double expected_s = 2.0 * (peak - 1000.0) / 2000.0;
  EXPECT_NEAR(secs(m.end_time() - 1s), expected_s, secs(kStep));
  EXPECT_NEAR(m.position_at(1s + from_seconds(expected_s / 2)), -500.0, 1e-3);
  EXPECT_NEAR(std::abs(m.velocity_at(1s + from_seconds(expected_s / 2))), peak, 1.0);
}

TEST(PtuMotion, AccelerationIsBoundedAlongTheWay) {
  AxisMotion m;
  const MotionLimits lim{2902.0, 1000.0, 2000.0};
  m.move_to(3000.0, lim, 0s);
  m.move_to(-2000.0, lim, 700ms);  // reversal on the fly (immediate mode, B6)
  double prev_v = m.velocity_at(700ms);
  for (Nanos t = 701ms; t < m.end_time(); t += kStep) {
    const double v = m.velocity_at(t);
    // Jumps only at the start/stop speed, otherwise |dv| <= a·dt.
    const bool base_jump = std::abs(std::abs(prev_v) - 1000.0) < 3.0 || std::abs(prev_v) < 1e-9;
    if (!base_jump) {
      EXPECT_LE(std::abs(v - prev_v), 2000.0 * 1e-3 + 1e-6) << secs(t);
    }
    prev_v = v;
  }
  EXPECT_DOUBLE_EQ(m.position_at(m.end_time()), -2000.0);
}

TEST(PtuMotion, ReversalEndsOnTheNewTarget) {
  AxisMotion direct;
  const MotionLimits lim{1000.0, 0.0, 2000.0};
  direct.move_to(0.0, lim, 0s);
  AxisMotion m;
  m.move_to(2000.0, lim, 0s);
  m.move_to(0.0, lim, 1s);
  EXPECT_GT(m.position_at(1200ms), m.position_at(1s));  // still braking forward
  EXPECT_LT(m.velocity_at(m.end_time() - 100ms), 0.0);  // then coming back
  EXPECT_DOUBLE_EQ(m.position_at(m.end_time() + 1ms), 0.0);
}

TEST(PtuMotion, HaltDeceleratesToAWholePosition) {
  AxisMotion m;
  const MotionLimits lim{1000.0, 0.0, 2000.0};
  m.move_to(3000.0, lim, 0s);
  const double p_halt = m.position_at(1s);  // cruising at 1000 pos/s
  m.halt(lim, 1s);
  const double stop_dist = 1000.0 * 1000.0 / (2.0 * 2000.0);  // 250
  EXPECT_NEAR(secs(m.end_time() - 1s), 0.5, 0.002);
  const double p_end = m.position_at(m.end_time());
  EXPECT_GE(p_end, p_halt + stop_dist - 1e-6);
  EXPECT_LE(p_end, p_halt + stop_dist + 1.0);
  EXPECT_DOUBLE_EQ(p_end, std::round(p_end));
}

TEST(PtuMotion, ExitTimeFindsTheStopCrossing) {
  AxisMotion m;
  m.move_to(5000.0, MotionLimits{1000.0, 1000.0, 2000.0}, 0s);  // constant 1000 pos/s
  const auto t = m.exit_time(-3120.0, 3120.0, 0s);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(secs(*t), 3.12, 1e-6);
  EXPECT_FALSE(m.exit_time(-6000.0, 6000.0, 0s).has_value());
}

}  // namespace
}  // namespace eyecontact::ptu
