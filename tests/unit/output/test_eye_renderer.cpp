// EyeRenderer on real OpenCV images: the irises follow the gaze's sign (dark-pixel centroid), stay
// inside the eye at the limits, and the eyelid covers the expected part of the eye for each
// blink frame. (No heap allocation per frame: test_eye_renderer_no_alloc.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "eyecontact/output/blink_animation.hpp"
#include "eyecontact/output/eye_renderer.hpp"

namespace eyecontact::output {
namespace {

// Pixels inside this radius of an eye are sclera, iris or lid, never the dark rim.
double inner_radius(const EyeRenderer& r, int eye) {
  return r.layout(eye).radius_px * (1.0 - r.params().rim_ratio) - 2.0;
}

struct Blob {
  cv::Point2d centroid;
  int pixels = 0;
};

// The dark pixels (iris and pupil) inside an eye.
Blob dark_blob(const cv::Mat& img, const EyeRenderer& r, int eye) {
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  const EyeLayout& e = r.layout(eye);
  const double rin = inner_radius(r, eye);
  double sx = 0, sy = 0;
  Blob b;
  for (int y = 0; y < gray.rows; ++y)
    for (int x = 0; x < gray.cols; ++x) {
      if (std::hypot(x - e.centre.x, y - e.centre.y) > rin) continue;
      if (gray.at<std::uint8_t>(y, x) >= 128) continue;
      sx += x;
      sy += y;
      ++b.pixels;
    }
  if (b.pixels) b.centroid = {sx / b.pixels, sy / b.pixels};
  return b;
}

// The part of an eye (inside the rim) that shows eyelid: skin or lash colour.
double lid_fraction(const cv::Mat& img, const EyeRenderer& r, int eye) {
  const EyeLayout& e = r.layout(eye);
  const double rin = inner_radius(r, eye);
  const auto near = [](const cv::Vec3b& p, const cv::Scalar& c) {
    return std::abs(p[0] - c[0]) + std::abs(p[1] - c[1]) + std::abs(p[2] - c[2]) < 40;
  };
  int lid = 0, all = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      if (std::hypot(x - e.centre.x, y - e.centre.y) > rin) continue;
      ++all;
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      lid += near(p, r.params().lid) || near(p, r.params().lid_edge);
    }
  return static_cast<double>(lid) / all;
}

// The area of a disc of radius rad above the line y = line (image y grows downwards), as a
// fraction of the disc.
double disc_fraction_above(double centre_y, double rad, double line) {
  const double h = std::clamp(line - (centre_y - rad), 0.0, 2.0 * rad);  // segment height
  const double seg = rad * rad * std::acos((rad - h) / rad) - (rad - h) * std::sqrt(2 * rad * h - h * h);
  return seg / (std::numbers::pi * rad * rad);
}

cv::Mat render(const EyeRenderer& r, double pan, double tilt, double closure = 0.0) {
  cv::Mat img;
  r.render(EyePose{pan, tilt, closure}, img);
  return img;
}

TEST(EyeRenderer, FrameHasTheConfiguredSizeAndTwoEyes) {
  EyeRendererParams p;
  p.width_px = 1280;
  p.height_px = 720;
  const EyeRenderer r(p);
  cv::Mat img(10, 10, CV_8UC1);
  r.render({}, img);
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 720);
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_LT(r.layout(0).centre.x, 640.0);
  EXPECT_GT(r.layout(1).centre.x, 640.0);
  // Both eyes fit into the frame; the background (projector off) is black.
  for (int eye = 0; eye < 2; ++eye) {
    const EyeLayout& e = r.layout(eye);
    EXPECT_GE(e.centre.x - e.radius_px, 0.0);
    EXPECT_LE(e.centre.x + e.radius_px, 1279.0);
    EXPECT_GE(e.centre.y - e.radius_px, 0.0);
    EXPECT_LE(e.centre.y + e.radius_px, 719.0);
  }
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(360, 640), cv::Vec3b(0, 0, 0));  // between the eyes
}

TEST(EyeRenderer, StraightGazeCentresTheIrises) {
  const EyeRenderer r;
  const cv::Mat img = render(r, 0.0, 0.0);
  for (int eye = 0; eye < 2; ++eye) {
    const Blob b = dark_blob(img, r, eye);
    ASSERT_GT(b.pixels, 1000);
    // The highlight (up-left) pulls the centroid a little down-right.
    EXPECT_NEAR(b.centroid.x, r.layout(eye).centre.x, 3.0) << eye;
    EXPECT_NEAR(b.centroid.y, r.layout(eye).centre.y, 3.0) << eye;
  }
}

TEST(EyeRenderer, IrisesFollowTheSignOfTheGaze) {
  const EyeRenderer r;
  const cv::Mat centre = render(r, 0, 0);
  for (int eye = 0; eye < 2; ++eye) {
    const cv::Point2d c0 = dark_blob(centre, r, eye).centroid;
    const double travel = r.layout(eye).travel_px;
    // pan > 0: toward the robot's left = the viewer's right = +x in the image.
    const cv::Point2d left = dark_blob(render(r, 0.5, 0), r, eye).centroid;
    const cv::Point2d right = dark_blob(render(r, -0.5, 0), r, eye).centroid;
    const cv::Point2d up = dark_blob(render(r, 0, 0.4), r, eye).centroid;
    const cv::Point2d down = dark_blob(render(r, 0, -0.4), r, eye).centroid;
    EXPECT_GT(left.x - c0.x, 0.4 * travel) << eye;
    EXPECT_LT(right.x - c0.x, -0.4 * travel) << eye;
    EXPECT_NEAR(left.y, c0.y, 2.0);
    EXPECT_LT(up.y - c0.y, -0.3 * travel) << eye;
    EXPECT_GT(down.y - c0.y, 0.3 * travel) << eye;
    EXPECT_NEAR(up.x, c0.x, 2.0);
    // The amount follows the spherical eyeball model: travel · sin(angle).
    EXPECT_NEAR(left.x - c0.x, travel * std::sin(0.5), 3.0);
    EXPECT_NEAR(up.y - c0.y, -travel * std::sin(0.4), 3.0);
  }
}

TEST(EyeRenderer, MirrorSwapsLeftAndRight) {
  EyeRendererParams p;
  p.mirror = true;
  const EyeRenderer r(p);
  const cv::Point2d c0 = dark_blob(render(r, 0, 0), r, 0).centroid;
  EXPECT_LT(dark_blob(render(r, 0.5, 0), r, 0).centroid.x - c0.x, -20.0);
  EXPECT_LT(dark_blob(render(r, 0, 0.4), r, 0).centroid.y - c0.y, -20.0);  // tilt unchanged
}

TEST(EyeRenderer, GazeIsClampedAndTheIrisStaysInsideTheEye) {
  const EyeRenderer r;  // max eye turn 90° (paper Table 1)
  const cv::Mat limit = render(r, std::numbers::pi / 2, 0);
  const cv::Mat beyond = render(r, 3.0, 0);
  EXPECT_EQ(cv::norm(limit, beyond, cv::NORM_INF), 0.0);  // pan beyond 90° = pan at 90°

  const int full = dark_blob(render(r, 0, 0), r, 0).pixels;
  for (const auto& [pan, tilt] : {std::pair{1.6, 0.0}, {-1.6, 0.0}, {0.0, 1.6}, {0.0, -1.6},
                                  {1.2, 1.2}, {-1.5, -1.5}}) {
    const cv::Point2d off = r.iris_offset_px(pan, tilt);
    EXPECT_LE(std::hypot(off.x, off.y), r.layout(0).travel_px + 1e-9);
    // The whole iris is still drawn: its dark area is not cut by the rim.
    const Blob b = dark_blob(render(r, pan, tilt), r, 0);
    EXPECT_NEAR(b.pixels, full, 0.03 * full) << pan << "," << tilt;
  }

  EyeRendererParams p;
  p.max_eye_turn_rad = deg_to_rad(30.0);
  const EyeRenderer narrow(p);
  EXPECT_NEAR(narrow.iris_offset_px(1.0, 0).x, narrow.layout(0).travel_px * 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(narrow.iris_offset_px(std::nan(""), 0).x, 0.0);  // garbage in, centre out
}

TEST(EyeRenderer, EyelidCoversTheExpectedPartForEachBlinkFrame) {
  const EyeRenderer r;
  const BlinkAnimation blink;
  for (const BlinkFrame f : {BlinkFrame::kOpen, BlinkFrame::kPartiallyClosed, BlinkFrame::kClosed,
                             BlinkFrame::kPartiallyOpen}) {
    const double closure = blink.closure_of(f);
    const cv::Mat img = render(r, 0.2, 0.1, closure);
    for (int eye = 0; eye < 2; ++eye) {
      const double expected = disc_fraction_above(r.layout(eye).centre.y, inner_radius(r, eye),
                                                  r.lid_edge_y_px(eye, closure));
      EXPECT_NEAR(lid_fraction(img, r, eye), expected, 0.03)
          << to_string(f) << " eye " << eye;
    }
  }
  // Fully closed hides the iris; half closed hides the upper part only.
  EXPECT_EQ(dark_blob(render(r, 0, 0, 1.0), r, 0).pixels, 0);
  const Blob half = dark_blob(render(r, 0, 0, 0.5), r, 0);
  EXPECT_GT(half.pixels, 100);
  EXPECT_GT(half.centroid.y, r.layout(0).centre.y);
  // Closure grows monotonically with the frames' order.
  double last = -1;
  for (double c : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const double now = lid_fraction(render(r, 0, 0, c), r, 1);
    EXPECT_GT(now, last) << c;
    last = now;
  }
  EXPECT_GT(last, 0.97);
}

}  // namespace
}  // namespace eyecontact::output
