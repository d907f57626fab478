// Pose geometry without images: landmarks projected from the generic face at a known pose must
// give that pose back, with the project's signs (vision/types.hpp); the frame conversions agree with each other.
#include <gtest/gtest.h>


#include "eyecontact/vision/frontal_face.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/one_euro.hpp"

namespace eyecontact::vision {
namespace {

const CameraIntrinsics kK = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));

// Projects a model point of `pose` (camera body frame) into the image.
cv::Point2f project(const HeadPose& pose, const Eigen::Vector3d& head_m, const CameraIntrinsics& k) {
  const Eigen::Vector3d b = pose.rotation * head_m + pose.position_m;  // camera body
  // body (x fwd, y left, z up) -> OpenCV (x right, y down, z fwd)
  const double x = -b.y(), y = -b.z(), z = b.x();
  return {static_cast<float>(k.fx_px * x / z + k.cx_px), static_cast<float>(k.fy_px * y / z + k.cy_px)};
}

std::array<cv::Point2f, 68> synth_68(const HeadPose& pose, const CameraIntrinsics& k) {
  std::array<cv::Point2f, 68> lm{};
  for (const ModelPoint& p : dlib68_model_points())
    lm[static_cast<std::size_t>(p.index)] = project(pose, p.head_m, k);
  return lm;
}

TEST(HeadPose, RecoversKnownPosesFromExactLandmarks) {
  for (double yaw : {-40.0, -15.0, 0.0, 25.0, 40.0})
    for (double pitch : {-20.0, 0.0, 15.0})
      for (double roll : {-20.0, 0.0, 10.0}) {
        const HeadPose truth = pose_from_camera_angles({0.9, 0.12, -0.05}, deg_to_rad(yaw),
                                                       deg_to_rad(pitch), deg_to_rad(roll));
        const HeadPose got = solve_pose_68(synth_68(truth, kK), kK);
        ASSERT_EQ(got.quality, PoseQuality::kFine);
        EXPECT_NEAR(rad_to_deg(got.yaw_rad), yaw, 0.05);
        EXPECT_NEAR(rad_to_deg(got.pitch_rad), pitch, 0.05);
        EXPECT_NEAR(rad_to_deg(got.roll_rad), roll, 0.05);
        EXPECT_NEAR((got.position_m - truth.position_m).norm(), 0.0, 1e-3);
        EXPECT_LT(got.reprojection_px, 0.05);
      }
}

TEST(HeadPose, SignsFollowTheSpec) {
  // Facing the camera squarely: the nose tip projects onto the face's centre line.
  const HeadPose front = pose_from_camera_angles({1.0, 0, 0}, 0, 0, 0);
  const auto nose = [](const HeadPose& p) { return project(p, dlib68_model_points()[6].head_m, kK); };
  ASSERT_EQ(dlib68_model_points()[6].index, 30);  // nose tip
  EXPECT_NEAR(nose(front).x, kK.cx_px, 1e-3);
  // Yaw > 0 = the person turns toward their own left = toward the image's right.
  EXPECT_GT(nose(pose_from_camera_angles({1.0, 0, 0}, deg_to_rad(20), 0, 0)).x, kK.cx_px + 5);
  // Pitch > 0 = looking up = the nose moves up in the image (smaller y).
  EXPECT_LT(nose(pose_from_camera_angles({1.0, 0, 0}, 0, deg_to_rad(20), 0)).y,
            nose(front).y - 5);
  // Roll > 0 = the head's image turns counter-clockwise: the person's left eye (image right)
  // rises.
  const HeadPose rolled = pose_from_camera_angles({1.0, 0, 0}, 0, 0, deg_to_rad(20));
  const Eigen::Vector3d left_eye = dlib68_model_points()[13].head_m;  // dlib 45
  ASSERT_EQ(dlib68_model_points()[13].index, 45);
  EXPECT_GT(project(front, left_eye, kK).x, kK.cx_px);
  EXPECT_LT(project(rolled, left_eye, kK).y, project(front, left_eye, kK).y - 5);
}

TEST(HeadPose, SightAnglesAreZeroWhenLookingAtTheCameraFromOffAxis) {
  // A head 1 m away, 0.4 m to the camera's left, turned to face the camera exactly.
  const Eigen::Vector3d pos(1.0, 0.4, 0.0);
  // The camera is then on the person's left: they turn left (yaw > 0) to look at it.
  const double toward = std::atan2(0.4, 1.0);
  const HeadPose p = pose_from_camera_angles(pos, toward, 0.0, 0.0);
  EXPECT_NEAR(p.sight_yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(p.sight_pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(p.yaw_rad, toward, 1e-9);
  // Facing parallel to the optical axis, they look past the camera, to its right.
  const HeadPose away = pose_from_camera_angles(pos, 0.0, 0.0, 0.0);
  EXPECT_NEAR(away.sight_yaw_rad, -toward, 1e-9);
}

TEST(HeadPose, RoomFrameUsesTheCameraPose) {
  // The robot config's camera: at (1.5, 0, 1.2) looking back along −x, tilted 10° down.
  const Pose3 camera = Pose3::from_ypr({1.5, 0.0, 1.2}, kPi, deg_to_rad(-10.0), 0.0);
  const HeadPose p = pose_from_camera_angles({1.2, 0, 0}, deg_to_rad(30), 0.0, 0.0);
  const HeadObservation o = to_room(p, camera, Nanos{7}, 0.5);
  EXPECT_TRUE(o.visible);
  EXPECT_EQ(o.stamp, Nanos{7});
  EXPECT_NEAR(o.x_m, 1.5 - 1.2 * std::cos(deg_to_rad(10.0)), 1e-9);
  EXPECT_NEAR(o.z_m, 1.2 - 1.2 * std::sin(deg_to_rad(10.0)), 1e-9);
  // Facing the camera = facing +x and up by the camera's tilt; 30° to their left = CCW.
  EXPECT_NEAR(rad_to_deg(o.yaw_rad), 30.0, 2.0);
  EXPECT_GT(o.yaw_rad, 0.0);
  EXPECT_NEAR(rad_to_deg(o.pitch_rad), 10.0 * std::cos(deg_to_rad(30.0)), 1.0);
}

TEST(HeadPose, KeypointPoseIsCoarseButSigned) {
  const HeadPose truth = pose_from_camera_angles({1.0, 0, 0}, deg_to_rad(35), 0, 0);
  std::array<cv::Point2f, kBlazeKeypoints> kp{};
  for (const ModelPoint& m : blazeface_model_points())
    kp[static_cast<std::size_t>(m.index)] = project(truth, m.head_m, kK);
  const HeadPose got = solve_pose_keypoints(kp, kK);
  EXPECT_EQ(got.quality, PoseQuality::kCoarse);
  EXPECT_NEAR(rad_to_deg(got.yaw_rad), 35.0, 1.0);
}

TEST(FrontalDebouncer, NeedsRunsOfFramesBothWays) {
  FrontalDebouncer d(3, 2);
  EXPECT_FALSE(d.update(true));
  EXPECT_FALSE(d.update(true));
  EXPECT_FALSE(d.update(false));  // broken run
  EXPECT_FALSE(d.update(true));
  EXPECT_FALSE(d.update(true));
  EXPECT_TRUE(d.update(true));
  EXPECT_TRUE(d.update(false));
  EXPECT_TRUE(d.update(true));
  EXPECT_TRUE(d.update(false));
  EXPECT_FALSE(d.update(false));
}

TEST(OneEuroFilter, SmoothsNoiseAndFollowsASteadyTurn) {
  OneEuroFilter still(1.0, 0.0);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double noisy = (i % 2 == 0 ? 1.0 : -1.0) * 0.05;
    const double y = still(noisy, Nanos{static_cast<std::int64_t>(i) * 33'333'333});
    if (i > 30) worst = std::max(worst, std::abs(y));
  }
  EXPECT_LT(worst, 0.02);  // ±0.05 alternating noise is attenuated below 0.02
  OneEuroFilter moving(1.0, 0.5);
  double y = 0.0;
  for (int i = 0; i < 90; ++i) y = moving(0.01 * i, Nanos{static_cast<std::int64_t>(i) * 33'333'333});
  EXPECT_NEAR(y, 0.89, 0.05);  // a ramp is followed with little lag
}

}  // namespace
}  // namespace eyecontact::vision
