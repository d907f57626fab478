// Scan → room points (BTM step 1) and the paper's likelihood α of a contour.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <span>

#include "eyecontact/tracking/body_filter.hpp"
#include "eyecontact/tracking/scan_points.hpp"
#include "test_support/scan_synth.hpp"

namespace eyecontact {
namespace {

TEST(ScanPoints, MapsStepsIntoTheRoomFrameAndDropsErrorCodesAndFarReturns) {
  const LaserGeometry g(Pose2{1.0, 2.0, deg_to_rad(90.0)});  // laser looks along +y of the room
  LaserScan s;
  s.first_step = 380;
  s.count = 9;
  s.ranges_mm = {};
  s.ranges_mm[4] = 1000;  // step 384: straight ahead → (1, 3)
  s.ranges_mm[0] = 7;     // error code
  s.ranges_mm[1] = 19;    // error code
  s.ranges_mm[2] = 20;    // DMIN: a distance
  s.ranges_mm[3] = 4000;  // beyond the 3 m tracking distance
  s.ranges_mm[5] = 5700;  // beyond DMAX
  s.ranges_mm[6] = 0;     // error code
  s.ranges_mm[7] = 0;
  s.ranges_mm[8] = 2000;  // step 388: 4 steps CCW of straight ahead
  ScanPoints pts;
  scan_to_points(s, g, 3.0, pts);
  ASSERT_EQ(pts.count, 3u);
  EXPECT_EQ(pts.dropped_error_codes, 4u);
  EXPECT_EQ(pts.dropped_far, 2u);
  EXPECT_EQ(pts.step[1], 384);
  EXPECT_NEAR(pts.room_m[1].x(), 1.0, 1e-9);
  EXPECT_NEAR(pts.room_m[1].y(), 3.0, 1e-9);
  const double a = deg_to_rad(90.0) + 4.0 * 2.0 * kPi / 1024.0;
  EXPECT_NEAR(pts.room_m[2].x(), 1.0 + 2.0 * std::cos(a), 1e-9);
  EXPECT_NEAR(pts.room_m[2].y(), 2.0 + 2.0 * std::sin(a), 1e-9);
  // The 4 m return still counts for occlusion; beyond DMAX and code 0 saw nothing in range;
  // the other codes say nothing.
  EXPECT_NEAR(pts.range_at(383), 4.0, 1e-6);
  EXPECT_EQ(pts.range_at(385), ScanPoints::kNothingM);
  EXPECT_EQ(pts.range_at(386), ScanPoints::kNothingM);
  EXPECT_EQ(pts.range_at(380), 0.0);
  EXPECT_EQ(pts.range_at(381), 0.0);
  EXPECT_EQ(pts.range_at(379), -1.0);  // not scanned
  EXPECT_EQ(g.step_of(Eigen::Vector2d(1.0, 5.0)), 384);
}

TEST(ScanPoints, TheSectorTestMatchesTheStepRange) {
  BodyTrackerParams p;
  p.laser_pose = Pose2{0.5, -0.2, deg_to_rad(30.0)};
  const LaserGeometry g = LaserGeometry::from(p);
  test::ScanSynth synth(p.laser_pose, test::SynthRoom{}, 1);
  ScanPoints pts;
  scan_to_points(synth.scan(std::span<const test::SynthBody>{}, 0), g, p.tracking_distance_m, pts);
  int inside = 0;
  for (int deg = -180; deg < 180; ++deg) {
    const double a = p.laser_pose.yaw_rad + deg_to_rad(deg + 0.5);
    const Eigen::Vector2d q{p.laser_pose.x_m + std::cos(a), p.laser_pose.y_m + std::sin(a)};
    const bool by_step = pts.range_at(g.step_of(q)) >= 0.0;
    EXPECT_EQ(pts.in_sector(q.x(), q.y()), by_step) << deg;
    inside += by_step ? 1 : 0;
  }
  EXPECT_NEAR(inside, 240, 1);  // the URG-04LX's 240° (steps 44..725)
}

TEST(EllipseLikelihood, TheTrueEllipseFitsBestAndOnlyTheNearSideIsEvaluated) {
  const Pose2 laser{};
  test::ScanSynth synth(laser, test::SynthRoom{}, 3, /*noise=*/false);
  const std::array<test::SynthBody, 1> body{{{1.5, 0.0, kPi}}};
  const LaserScan scan = synth.scan(body, 0);
  BodyTrackerParams p;
  const LaserGeometry g = LaserGeometry::from(p);
  ScanPoints pts;
  scan_to_points(scan, g, p.tracking_distance_m, pts);
  EllipseLikelihood lik(p);
  const int s0 = pts.first_step, s1 = pts.last_step;
  int visible = 0;
  double d_max = 0.0;
  const double at_truth = lik.log_alpha(1.5, 0.0, kPi, g, pts, s0, s1, nullptr, 0, visible, d_max);
  EXPECT_LT(d_max, 0.015);
  EXPECT_GT(visible, 8);
  EXPECT_LT(visible, p.evaluation_points / 2 + 2);  // the near half only
  // Same ellipse turned by π: identical (the ambiguity §4 of the issue is about).
  int v2 = 0;
  double d2 = 0.0;
  EXPECT_NEAR(lik.log_alpha(1.5, 0.0, 0.0, g, pts, s0, s1, nullptr, 0, v2, d2), at_truth, 1e-9);
  // Shifted 5 cm or turned 30°: clearly worse.
  EXPECT_LT(lik.log_alpha(1.55, 0.0, kPi, g, pts, s0, s1, nullptr, 0, v2, d2), at_truth - 1.0);
  EXPECT_LT(lik.log_alpha(1.5, 0.0, kPi + deg_to_rad(30.0), g, pts, s0, s1, nullptr, 0, v2, d2), at_truth - 1.0);
}

}  // namespace
}  // namespace eyecontact
