// Scan → room points and the distance image (BTM steps 1–2).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <span>

#include <opencv2/imgproc.hpp>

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
  DistanceImage img(0.01, 0.6, 0.4);
  img.build(pts, {1.0, 0.2});
  EXPECT_EQ(img.points_inside(), 2);
  EXPECT_NEAR(img.lookup({1.0, 0.0}), 0.0, 0.011);
  EXPECT_NEAR(img.lookup({1.2, 0.0}), 0.2, 0.011);
  EXPECT_NEAR(img.lookup({1.0, 0.3}), 0.2, 0.011);
  EXPECT_NEAR(img.lookup({1.1, 0.1}), std::hypot(0.1, 0.1), 0.011);
  EXPECT_NEAR(img.lookup_squared(1.1, 0.1), 0.02, 0.003);
  EXPECT_NEAR(img.lookup({1.55, 0.2}), 0.4, 1e-6);  // 0.45 m away: saturated at the margin
  EXPECT_DOUBLE_EQ(img.lookup({5.0, 5.0}), 0.4);   // outside the image: saturated
  // Points outside the square around the centre do not count.
  img.build(pts, {3.0, 3.0});
  EXPECT_EQ(img.points_inside(), 0);
  EXPECT_NEAR(img.lookup({3.0, 3.0}), 0.4, 1e-6);
  pts.count = 0;
  img.build(pts, {1.0, 0.0});
  EXPECT_NEAR(img.lookup({1.0, 0.0}), 0.4, 1e-6);
}

TEST(DistanceImage, AgreesWithOpenCvsExactDistanceTransformCellForCell) {
  // A synthetic scan's points near a body, and a random scatter: our EDT against
  // cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE), which is exact.
  BodyTrackerParams p;
  const LaserGeometry g = LaserGeometry::from(p);
  test::ScanSynth synth(g.pose, test::SynthRoom{}, 5);
  const std::array<test::SynthBody, 2> bodies{{{1.5, 0.0, kPi}, {1.8, 0.35, 2.0}}};
  ScanPoints pts;
  scan_to_points(synth.scan(bodies, 0), g, p.tracking_distance_m, pts);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int round = 0; round < 2; ++round) {
    if (round == 1) {  // a scatter of isolated points instead
      pts.count = 25;
      for (std::size_t i = 0; i < pts.count; ++i) pts.room_m[i] = {1.5 + u(rng), u(rng)};
    }
    DistanceImage img(p.cell_m, p.image_half_size_m, p.image_margin_m);
    img.build(pts, {1.5, 0.1});
    ASSERT_GT(img.points_inside(), 10);
    const int n = img.size_cells();
    cv::Mat src(n, n, CV_8UC1, cv::Scalar(255));
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        if (img.cell_d2(c, r) == 0.0F) src.at<std::uint8_t>(r, c) = 0;
      }
    }
    cv::Mat dist;
    cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    double worst = 0.0;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double ours = std::sqrt(static_cast<double>(img.cell_d2(c, r)));
        worst = std::max(worst, std::abs(ours - dist.at<float>(r, c)));
      }
    }
    EXPECT_LT(worst, 1e-3) << "round " << round;
  }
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
  DistanceImage img(p.cell_m, p.image_half_size_m, p.image_margin_m);
  // Off the cell grid of the contour points, so both ellipses below read the same cells.
  img.build(pts, {1.5037, 0.0041});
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
