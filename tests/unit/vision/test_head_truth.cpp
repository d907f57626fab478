// The ArUco ground-truth tool: a marker rendered exactly (a plane under a homography is an exact
// image of a planar marker) at known poses is recovered; the evaluator calibrates the constant
// marker↔head offset and bins the errors by true yaw.
#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/head_truth.hpp"

namespace eyecontact::vision {
namespace {

const CameraIntrinsics kTruthCamera = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
const Eigen::Matrix3d kCvToBody = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
// The marker's axes (x right, y up, z out of it) on a head that faces the camera squarely.
const Eigen::Matrix3d kMarkerOnFrontalHead =
    (Eigen::Matrix3d() << 0, 0, -1, -1, 0, 0, 0, 1, 0).finished();

// Renders marker 0 of DICT_4X4_50 (side `side_m`) with rotation `r_body` at `p_body`.
cv::Mat render_marker(const Eigen::Matrix3d& r_body, const Eigen::Vector3d& p_body, double side_m) {
  cv::Mat marker;
  cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), 0, 200, marker, 1);
  cv::Mat tile(300, 300, CV_8UC1, cv::Scalar(255));  // a white quiet zone around the marker
  marker.copyTo(tile(cv::Rect(50, 50, 200, 200)));
  const double h = 0.5 * side_m * 300.0 / 200.0;  // the tile's half side in metres
  const Eigen::Matrix3d r_cv = kCvToBody.transpose() * r_body;
  const Eigen::Vector3d t_cv = kCvToBody.transpose() * p_body;
  std::vector<cv::Point2f> dst;
  for (const auto& c : {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0),
                        Eigen::Vector3d(h, -h, 0), Eigen::Vector3d(-h, -h, 0)}) {
    const Eigen::Vector3d q = r_cv * c + t_cv;
    dst.emplace_back(static_cast<float>(kTruthCamera.fx_px * q.x() / q.z() + kTruthCamera.cx_px),
                     static_cast<float>(kTruthCamera.fy_px * q.y() / q.z() + kTruthCamera.cy_px));
  }
  const std::vector<cv::Point2f> src{{0, 0}, {300, 0}, {300, 300}, {0, 300}};
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(128));
  cv::warpPerspective(tile, image, cv::getPerspectiveTransform(src, dst), image.size(),
                      cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  return image;
}

Eigen::Matrix3d marker_for_head(const HeadPose& head, const Eigen::Matrix3d& offset) {
  // marker = head · Rz(π)ᵀ · frontal marker, turned by a fixed mounting offset.
  return head.rotation * Eigen::AngleAxisd(-kPi, Eigen::Vector3d::UnitZ()).matrix() *
         kMarkerOnFrontalHead * offset;
}

TEST(ArucoMarkerTracker, RecoversRenderedMarkerPoses) {
  // A 10 cm marker at 0.6 m (≈90 px): a single marker's rotation is at its weakest when it
  // faces the camera (docs/vision.md: prefer a ChArUco board on the headband).
  ArucoMarkerTracker tracker(ArucoOptions{cv::aruco::DICT_4X4_50, 0, 0.10});
  for (double yaw : {-50.0, -30.0, 0.0, 20.0, 45.0}) {
    SCOPED_TRACE(yaw);
    const HeadPose head = pose_from_camera_angles({0.6, 0.05, 0.02}, deg_to_rad(yaw),
                                                  deg_to_rad(5.0), deg_to_rad(-3.0));
    const Eigen::Matrix3d r = marker_for_head(head, Eigen::Matrix3d::Identity());
    const MarkerPose m = tracker.detect(render_marker(r, head.position_m, 0.10), kTruthCamera);
    ASSERT_TRUE(m.found);
    EXPECT_LT(rad_to_deg(Eigen::AngleAxisd(m.rotation.transpose() * r).angle()), 2.0);
    EXPECT_NEAR(m.position_m.norm(), head.position_m.norm(), 0.02);
  }
}

TEST(HeadTruthEvaluator, CalibratesTheMountingOffsetAndBinsErrorsByTrueYaw) {
  HeadTruthEvaluator eval(5);
  // The marker sits 10° pitched and 4° yawed on the headband.
  const Eigen::Matrix3d offset = (Eigen::AngleAxisd(deg_to_rad(10.0), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(deg_to_rad(4.0), Eigen::Vector3d::UnitY()))
                                     .matrix();
  const auto marker_at = [&](double yaw_deg) {
    const HeadPose head = pose_from_camera_angles({1.0, 0, 0}, deg_to_rad(yaw_deg), 0, 0);
    MarkerPose m;
    m.found = true;
    m.rotation = marker_for_head(head, offset);
    m.position_m = head.position_m;
    return m;
  };
  HeadPose none;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(eval.add(marker_at(0.0), none).calibrating);
  EXPECT_TRUE(eval.calibrated());
  // Estimates 3° off in yaw near frontal, 12° off at 50°; a missed frame at 75°.
  for (double yaw : {-20.0, 10.0}) {
    const HeadPose est = pose_from_camera_angles({1.0, 0, 0}, deg_to_rad(yaw + 3.0), 0, 0);
    const TruthSample s = eval.add(marker_at(yaw), est);
    EXPECT_NEAR(rad_to_deg(s.truth.yaw_rad), yaw, 1e-6);
  }
  eval.add(marker_at(50.0), pose_from_camera_angles({1.0, 0, 0}, deg_to_rad(38.0), 0, 0));
  eval.add(marker_at(75.0), none);
  eval.add(MarkerPose{}, none);
  EXPECT_EQ(eval.bins()[0].frames, 2u);
  EXPECT_NEAR(eval.bins()[0].mae_yaw_deg(), 3.0, 1e-6);
  EXPECT_NEAR(eval.bins()[0].mae_pitch_deg(), 0.0, 1e-6);
  EXPECT_NEAR(eval.bins()[1].mae_yaw_deg(), 12.0, 1e-6);
  EXPECT_EQ(eval.bins()[2].frames, 1u);
  EXPECT_EQ(eval.bins()[2].estimated, 0u);
  EXPECT_EQ(eval.frames_without_marker(), 1u);
}

}  // namespace
}  // namespace eyecontact::vision
