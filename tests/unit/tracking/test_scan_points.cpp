// Scan → room points and the distance image (BTM steps 1–2).
#include <gtest/gtest.h>

#include <array>

#include "eyecontact/tracking/body_filter.hpp"
#include "eyecontact/tracking/distance_image.hpp"
#include "eyecontact/tracking/scan_points.hpp"
#include "test_support/scan_synth.hpp"

namespace eyecontact {
namespace {

TEST(ScanPoints, MapsStepsIntoTheRoomFrameAndDropsErrorCodesAndFarReturns) {
  LaserGeometry g;
  g.pose = Pose2{1.0, 2.0, deg_to_rad(90.0)};  // laser looks along +y of the room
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
  // The 4 m return still counts for occlusion; the one beyond DMAX does not.
  EXPECT_NEAR(pts.range_at(383), 4.0, 1e-6);
  EXPECT_EQ(pts.range_at(385), 0.0);
  EXPECT_EQ(pts.range_at(379), -1.0);  // not scanned
  EXPECT_EQ(g.step_of(Eigen::Vector2d(1.0, 5.0)), 384);
}

TEST(DistanceImage, LookupIsTheDistanceToTheNearestScanPoint) {
  ScanPoints pts;
  pts.count = 2;
  pts.room_m[0] = {1.0, 0.0};
  pts.room_m[1] = {1.0, 0.5};
  DistanceImage img(0.01, 3.0, 0.4);
  img.build(pts);
  EXPECT_NEAR(img.lookup({1.0, 0.0}), 0.0, 0.011);
  EXPECT_NEAR(img.lookup({1.2, 0.0}), 0.2, 0.011);
  EXPECT_NEAR(img.lookup({1.0, 0.3}), 0.2, 0.011);
  EXPECT_NEAR(img.lookup({1.1, 0.1}), std::hypot(0.1, 0.1), 0.011);
  EXPECT_DOUBLE_EQ(img.lookup({5.0, 5.0}), 0.4);  // outside: saturated at the margin
  pts.count = 0;
  img.build(pts);
  EXPECT_DOUBLE_EQ(img.lookup({1.0, 0.0}), 0.4);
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
  DistanceImage img(p.cell_m, p.tracking_distance_m, p.image_margin_m);
  img.build(pts);
  EllipseLikelihood lik(p);
  int visible = 0;
  double d_max = 0.0;
  const double at_truth = lik.log_alpha(1.5, 0.0, kPi, g, pts, img, nullptr, 0, visible, d_max);
  EXPECT_LT(d_max, 0.015);
  EXPECT_GT(visible, 8);
  EXPECT_LT(visible, p.evaluation_points / 2 + 2);  // the near half only
  // Same ellipse turned by π: identical (the ambiguity §4 of the issue is about).
  int v2 = 0;
  double d2 = 0.0;
  EXPECT_NEAR(lik.log_alpha(1.5, 0.0, 0.0, g, pts, img, nullptr, 0, v2, d2), at_truth, 1e-9);
  // Shifted 5 cm or turned 30°: clearly worse.
  EXPECT_LT(lik.log_alpha(1.55, 0.0, kPi, g, pts, img, nullptr, 0, v2, d2), at_truth - 1.0);
  EXPECT_LT(lik.log_alpha(1.5, 0.0, kPi + deg_to_rad(30.0), g, pts, img, nullptr, 0, v2, d2), at_truth - 1.0);
}

}  // namespace
}  // namespace eyecontact
