// The rendered participant's geometry, exactly: mesh vertices project where the camera model
// says, hidden ones are hidden, and a mirrored head is the mirror image.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/landmarks.hpp"

namespace eyecontact::sim {
namespace {

using vision::CameraIntrinsics;

TEST(FaceMesh, IsTheCanonicalMeshAndThePnpModelsPoints) {
  EXPECT_EQ(FaceMesh::vertex_count(), 468);
  EXPECT_EQ(FaceMesh::triangle_count(), 898);
  for (int i = 0; i < FaceMesh::vertex_count(); ++i) {
    const int m = FaceMesh::mirror_vertex(i);
    ASSERT_EQ(FaceMesh::mirror_vertex(m), i);
    const Eigen::Vector3d a = FaceMesh::vertex_head_m(i), b = FaceMesh::vertex_head_m(m);
    EXPECT_NEAR(a.y(), -b.y(), 1e-9);  // head frame: y to the person's left
    EXPECT_NEAR(a.x(), b.x(), 1e-9);
    EXPECT_NEAR(a.z(), b.z(), 1e-9);
  }
  // The 68 landmarks' vertices are mirror-consistent, and the rigid ones are exactly the points
  // the pose solver fits: a rendered pose is the truth of the pose the HDTM should find.
  for (int l = 0; l < 68; ++l) {
    EXPECT_EQ(FaceMesh::mirror_vertex(FaceMesh::landmark_vertex(l)),
              FaceMesh::landmark_vertex(vision::mirrored_landmark(l)))
        << "landmark " << l;
  }
  for (const vision::ModelPoint& p : vision::dlib68_model_points())
    EXPECT_LT((FaceMesh::vertex_head_m(FaceMesh::landmark_vertex(p.index)) - p.head_m).norm(), 1e-7)
        << "landmark " << p.index;
}

// A texture in the mesh's own UV layout, black but for one white disc at vertex v's UV.
FaceTexture dot_texture(int v, int size = 1024, int radius = 12) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar::all(0));
  FaceTexture t = FaceTexture::uv_layout(img);
  cv::circle(t.image, cv::Point(cvRound(t.vertex_px[v].x * 16), cvRound(t.vertex_px[v].y * 16)),
             radius * 16, cv::Scalar::all(255), cv::FILLED, cv::LINE_AA, 4);
  t.skin_bgr = t.hair_bgr = cv::Vec3f(0, 0, 0);
  return t;
}

// The intensity-weighted centroid of the image within `r` px of `p`; false when nothing is lit.
bool centroid_near(const cv::Mat& img, cv::Point2d p, int r, cv::Point2d& c) {
  double sx = 0, sy = 0, sw = 0;
  for (int y = static_cast<int>(p.y) - r; y <= static_cast<int>(p.y) + r; ++y)
    for (int x = static_cast<int>(p.x) - r; x <= static_cast<int>(p.x) + r; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const double w = img.at<cv::Vec3b>(y, x)[1];
      sx += w * x, sy += w * y, sw += w;
    }
  if (sw <= 0) return false;
  c = {sx / sw, sy / sw};
  return true;
}

TEST(HeadRenderer, LandmarkVerticesAppearWhereTheCameraModelProjectsThem) {
  // The lab camera (640 × 480, 60°: f ≈ 554 px) looking at heads 1–1.2 m away, measured 8×
  // supersampled: the same lens with 8× the focal length, its principal point set so that the
  // vertex under test lands near the middle of a small image, off the pixel grid. The texture is
  // black but for a disc of 0.15 mm radius at the vertex's UV (≈ 0.6 px of the zoomed image, so
  // its centroid is the vertex's image even where the mesh's outline cuts the disc). Errors are
  // in the lab camera's pixels.
  constexpr int kTex = 4096, kDot = 4, kSide = 64;
  constexpr double kZoom = 8.0;
  const double f_lab = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0)).fx_px;
  FaceTexture t = FaceTexture::uv_layout(cv::Mat(kTex, kTex, CV_8UC3, cv::Scalar::all(0)));
  t.skin_bgr = t.hair_bgr = cv::Vec3f(0, 0, 0);
  RenderLook look = RenderLook::flat();
  look.background_top_bgr = look.background_bottom_bgr = cv::Vec3f(0, 0, 0);
  cv::Mat img;
  int checked = 0;
  double worst = 0.0;
  struct Case {
    double yaw, pitch, roll;
    Eigen::Vector3d pos;
  };
  const Case cases[] = {{0, 0, 0, {1.0, 0.0, 0.0}},
                        {25, -10, 15, {1.2, 0.1, -0.05}},
                        {-40, 20, -20, {1.1, -0.08, 0.08}}};
  for (const Case& c : cases) {
    const vision::HeadPose pose = vision::pose_from_camera_angles(
        c.pos, deg_to_rad(c.yaw), deg_to_rad(c.pitch), deg_to_rad(c.roll));
    // The inner lip points (60–67) lie in the fold of the closed mouth, under the lips once the
    // head turns: not part of what a camera sees.
    for (int l = 0; l < 60; ++l) {
      const int v = FaceMesh::landmark_vertex(l);
      const Eigen::Vector3d b = pose.rotation * FaceMesh::vertex_head_m(v) + pose.position_m;
      const double f = kZoom * f_lab, x = -b.y() / b.x(), y = -b.z() / b.x();
      const CameraIntrinsics k{f, f, 32.3 - f * x, 31.6 - f * y};
      HeadRenderer r(kSide, kSide, k);
      t.image.setTo(cv::Scalar::all(0));
      cv::circle(t.image, cv::Point(cvRound(t.vertex_px[v].x * 16), cvRound(t.vertex_px[v].y * 16)),
                 kDot * 16, cv::Scalar::all(255), cv::FILLED, cv::LINE_AA, 4);
      r.render(t, pose.rotation, pose.position_m, look, img);
      const cv::Point2d expected = r.project(v, pose.rotation, pose.position_m);
      // The camera model itself: OpenCV's projectPoints of the same point.
      std::vector<cv::Point2d> cvp;
      cv::projectPoints(std::vector<cv::Point3d>{{-b.y(), -b.z(), b.x()}}, cv::Vec3d(0, 0, 0),
                        cv::Vec3d(0, 0, 0),
                        cv::Matx33d(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1),
                        cv::noArray(), cvp);
      ASSERT_NEAR(cvp[0].x, expected.x, 1e-6);
      ASSERT_NEAR(cvp[0].y, expected.y, 1e-6);
      ASSERT_NEAR(expected.x, 32.3, 1e-6);
      // Turned away, behind the nose, or seen at a grazing angle (the dot shrinks to nothing).
      if (!r.visible_in_last(v) || r.facing_in_last(v) < 0.3) continue;
      cv::Point2d got;
      if (!centroid_near(img, expected, 6, got)) {
        double mx;
        cv::minMaxLoc(img.reshape(1), nullptr, &mx);
        ADD_FAILURE() << "landmark " << l << " yaw " << c.yaw << " facing " << r.facing_in_last(v)
                      << " brightest " << mx << " at " << expected;
        continue;
      }
      const double e = std::hypot(got.x - expected.x, got.y - expected.y) / kZoom;
      worst = std::max(worst, e);
      EXPECT_LE(e, 0.5) << "landmark " << l << " (v" << v << ") yaw " << c.yaw << " error ("
                        << got.x - expected.x << ", " << got.y - expected.y << ") facing "
                        << r.facing_in_last(v);
      ++checked;
    }
  }
  EXPECT_GE(checked, 120);  // most of the 3 × 60 are in view
  std::cout << "worst landmark vertex error " << worst << " px over " << checked << "\n";
}

TEST(HeadRenderer, HiddenVerticesAreHiddenAndTheOthersDrawn) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  HeadRenderer r(640, 480, k);
  cv::Mat img;
  const FaceTexture t = dot_texture(0);
  const int right_outer = FaceMesh::landmark_vertex(36), left_outer = FaceMesh::landmark_vertex(45);
  // Facing the camera: both outer eye corners. Turned 80° to the person's right (yaw < 0): the
  // right eye's outer corner has turned away, the left one faces the camera.
  auto pose = vision::pose_from_camera_angles({0.8, 0, 0}, 0, 0, 0);
  r.render(t, pose.rotation, pose.position_m, RenderLook::flat(), img);
  EXPECT_TRUE(r.visible_in_last(right_outer));
  EXPECT_TRUE(r.visible_in_last(left_outer));
  pose = vision::pose_from_camera_angles({0.8, 0, 0}, deg_to_rad(-80.0), 0, 0);
  r.render(t, pose.rotation, pose.position_m, RenderLook::flat(), img);
  EXPECT_FALSE(r.visible_in_last(right_outer));
  EXPECT_TRUE(r.visible_in_last(left_outer));
  // Something is drawn there (the head's outline), and the background elsewhere.
  const cv::Point2d p = r.project(FaceMesh::landmark_vertex(30), pose.rotation, pose.position_m);
  EXPECT_NE(img.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x)), img.at<cv::Vec3b>(5, 5));
  // Through the camera's plane (part of the head behind it): drawn without a fault.
  pose = vision::pose_from_camera_angles({0.03, 0, 0}, 0.3, 0, 0);
  r.render(t, pose.rotation, pose.position_m, RenderLook::flat(), img);
  EXPECT_EQ(img.size(), cv::Size(640, 480));
  // Behind the camera: nothing.
  pose = vision::pose_from_camera_angles({-0.8, 0, 0}, 0, 0, 0);
  r.render(t, pose.rotation, pose.position_m, RenderLook::flat(), img);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  double lo, hi;
  cv::minMaxLoc(grey.row(240), &lo, &hi);
  EXPECT_LE(hi - lo, 1.0);
}

TEST(HeadRenderer, AMirroredHeadIsTheMirrorImage) {
  // Pixel centres symmetric about the principal point: cx = (w − 1) / 2.
  const CameraIntrinsics k{560.0, 560.0, 319.5, 230.0};
  HeadRenderer r(640, 480, k);
  cv::Mat noise(256, 256, CV_8UC3);
  cv::RNG(7).fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  FaceTexture t = FaceTexture::uv_layout(noise);
  t.skin_bgr = {120, 140, 180};
  t.hair_bgr = {30, 40, 50};
  RenderLook look = RenderLook::random(3);
  look.noise_sigma = 0.0;
  look.blur_sigma_px = 0.0;
  const vision::HeadPose pose =
      vision::pose_from_camera_angles({1.1, 0.12, -0.05}, deg_to_rad(35), deg_to_rad(12), deg_to_rad(9));
  // The mirror: y → −y in the camera body and the head frames.
  const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const Eigen::Matrix3d rm = m * pose.rotation * m;
  const Eigen::Vector3d tm = m * pose.position_m;
  // As the pose solver sees them: yaw and roll negated, pitch kept.
  vision::HeadPose mirrored;
  mirrored.rotation = rm;
  mirrored.position_m = tm;
  vision::update_angles(mirrored);
  EXPECT_NEAR(mirrored.yaw_rad, -pose.yaw_rad, 1e-9);
  EXPECT_NEAR(mirrored.pitch_rad, pose.pitch_rad, 1e-9);
  EXPECT_NEAR(mirrored.roll_rad, -pose.roll_rad, 1e-9);
  for (int v = 0; v < FaceMesh::vertex_count(); ++v) {
    const cv::Point2d a = r.project(v, pose.rotation, pose.position_m);
    const cv::Point2d b = r.project(FaceMesh::mirror_vertex(v), rm, tm);
    ASSERT_NEAR(b.x, 639.0 - a.x, 1e-9);
    ASSERT_NEAR(b.y, a.y, 1e-9);
  }
  cv::Mat a, b, flipped;
  r.render(t, pose.rotation, pose.position_m, look, a);
  r.render(t.mirrored(), rm, tm, look.mirrored(), b);
  cv::flip(a, flipped, 1);
  cv::Mat diff;
  cv::absdiff(flipped, b, diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  // Identical but for rounding on pixels whose centre lies on a triangle's edge.
  EXPECT_LE(cv::countNonZero(grey > 2), static_cast<int>(grey.total() / 1000));
  EXPECT_GT(cv::norm(a, flipped, cv::NORM_L1), 0.0);  // the head is not symmetric in the image
}

TEST(HeadRenderer, ALookIsAFunctionOfItsSeed) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(320, 240, deg_to_rad(60.0));
  HeadRenderer r(320, 240, k);
  const FaceTexture t = dot_texture(1, 256, 4);
  const auto pose = vision::pose_from_camera_angles({0.9, 0, 0}, 0.2, 0.1, 0.0);
  cv::Mat a, b, c;
  r.render(t, pose.rotation, pose.position_m, RenderLook::random(11), a);
  r.render(t, pose.rotation, pose.position_m, RenderLook::random(11), b);
  r.render(t, pose.rotation, pose.position_m, RenderLook::random(12), c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace eyecontact::sim

namespace eyecontact::sim {
namespace {

TEST(HeadBenchmark, BinsAndTheSummaryCountWhatTheyShould) {
  std::vector<HeadBenchmarkSample> s;
  const auto add = [&](double yaw, bool detected, double est_yaw, double est_pitch = 0.0) {
    HeadBenchmarkSample x;
    x.yaw_deg = yaw;
    x.detected = detected;
    x.quality = detected ? vision::PoseQuality::kFine : vision::PoseQuality::kNone;
    x.est_yaw_deg = est_yaw;
    x.est_pitch_deg = est_pitch;
    s.push_back(x);
  };
  add(0, true, 2, 1);
  add(0, true, -4, -3);
  add(40, true, 37);
  add(40, false, 0);
  add(80, true, 70);
  add(80, true, -10);   // the wrong side
  add(-85, true, 179);  // errors wrap: 264° is −96°
  const auto bins = HeadBenchmark::bins(s);
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_EQ(bins[0].yaw_deg, -85.0);
  EXPECT_NEAR(bins[0].mae_yaw_deg, 96.0, 1e-9);
  EXPECT_EQ(bins[1].yaw_deg, 0.0);
  EXPECT_EQ(bins[1].n, 2);
  EXPECT_NEAR(bins[1].mae_yaw_deg, 3.0, 1e-9);
  EXPECT_NEAR(bins[1].bias_yaw_deg, -1.0, 1e-9);
  EXPECT_NEAR(bins[1].mae_pitch_deg, 2.0, 1e-9);
  EXPECT_NEAR(bins[2].detected_rate(), 0.5, 1e-9);
  EXPECT_NEAR(bins[2].mae_yaw_deg, 3.0, 1e-9);  // over the detected frames
  EXPECT_NEAR(bins[2].correct_side(), 0.5, 1e-9);  // the undetected frame counts as wrong
  EXPECT_NEAR(bins[3].correct_side(), 0.5, 1e-9);
  const HeadBenchmarkSummary m = HeadBenchmark::summary(s);
  EXPECT_NEAR(m.detected_45, 0.75, 1e-9);
  EXPECT_NEAR(m.mae_yaw_45, 3.0, 1e-9);
  EXPECT_NEAR(m.correct_side_beyond_75, 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.within_15_beyond_75, 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.mae_yaw_beyond_75, (10.0 + 90.0 + 96.0) / 3.0, 1e-9);
}

TEST(HeadBenchmark, AGridPointIsRenderedAtTheRequestedAngles) {
  const HeadBenchmarkGrid g;
  EXPECT_EQ(g.yaw_deg.size(), 37u);
  EXPECT_EQ(g.frames(3), 37u * 5u * 3u * 3u * 3u);
  const vision::HeadPose p = benchmark_pose(g, 35.0, -15.0, 20.0, 2.0, 99);
  EXPECT_NEAR(rad_to_deg(p.yaw_rad), 35.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(p.pitch_rad), -15.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(p.roll_rad), 20.0, 1e-9);
  EXPECT_NEAR(p.position_m.norm(), 2.0, 1e-9);
  EXPECT_GT(p.position_m.x(), 1.9);  // near the optical axis
}

}  // namespace
}  // namespace eyecontact::sim
