#include <gtest/gtest.h>

#include "eyecontact/core/clock.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

TEST(Clock, SteadyIsMonotonicAndSleepsToAbsoluteDeadline) {
  SteadyClock c;
  const Nanos a = c.now();
  c.sleep_until(a + 5ms);
  const Nanos b = c.now();
  EXPECT_GE(b - a, 5ms);
  EXPECT_LT(b - a, 500ms);
  EXPECT_FALSE(c.is_virtual());
}

TEST(Clock, WallClockIsNearTheEpochToday) {
  WallClock w;
  // After 2020-01-01 in nanoseconds since 1970.
  EXPECT_GT(w.now().count(), 1'577'836'800LL * 1'000'000'000LL);
}

TEST(Clock, VirtualClockMovesOnlyWhenAdvancedAndNeverBackwards) {
  VirtualClock v(10s);
  EXPECT_TRUE(v.is_virtual());
  EXPECT_EQ(v.now(), 10s);
  v.sleep_until(12s);
  EXPECT_EQ(v.now(), 12s);
  v.advance_to(11s);
  EXPECT_EQ(v.now(), 12s);
  v.advance_by(500ms);
  EXPECT_EQ(v.now(), 12500ms);
}

TEST(Clock, SecondsConversions) {
  EXPECT_DOUBLE_EQ(to_seconds(1500ms), 1.5);
  EXPECT_EQ(from_seconds(0.25), 250ms);
}

}  // namespace
}  // namespace eyecontact
