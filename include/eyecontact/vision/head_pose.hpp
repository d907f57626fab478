#pragma once
// HDTM step 3: head pose from 2D landmarks by cv::solvePnP (SQPnP, the global optimum; no
// dependence on the previous frame, so a frame's pose is a function of that frame) against a
// generic 3D face: points of the MediaPipe canonical face mesh (Apache-2.0; in npm
// @mediapipe/face_mesh, geometry_pipeline_metadata_landmarks.binarypb, extracted by
// tools/extract-canonical-mesh), scaled from cm to m. Only rigid points are used: eye corners,
// brows, nose, mouth corners and chin; the jaw contour and the lips deform.
// Pure functions of their inputs.

#include <array>
#include <span>

#include <opencv2/core/types.hpp>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/vision/types.hpp"

namespace eyecontact::vision {

// A landmark index (dlib 68 or BlazeFace keypoint) and its position on the generic head, in the
// head frame (x out of the face, y to the person's left, z up; metres; origin between the ears).
struct ModelPoint {
  int index;
  Eigen::Vector3d head_m;
};
std::span<const ModelPoint> dlib68_model_points();
std::span<const ModelPoint> blazeface_model_points();

// Fine pose from the 68 landmarks (quality kFine).
HeadPose solve_pose_68(const std::array<cv::Point2f, 68>& landmarks, const CameraIntrinsics& k);
// Coarse pose from BlazeFace's six keypoints (quality kCoarse): for wide yaw and for the
// permissive landmark-free path.
HeadPose solve_pose_keypoints(const std::array<cv::Point2f, kBlazeKeypoints>& keypoints,
                              const CameraIntrinsics& k);
// A coarse pose for a profile-cascade hit: yaw ±`yaw_rad` (sign from the side), pitch and roll
// 0, distance from the box width and a mean head width.
HeadPose profile_pose(const FaceBox& box, const CameraIntrinsics& k, double yaw_rad);

// Fills the angle fields of a pose from its rotation and position (camera body frame).
void update_angles(HeadPose& pose);

// The line of sight from a head at `position_m` (camera body frame) to the camera, as a frame: x
// along it, z as up as it gets. HeadPose::sight_* are the head's angles in it.
Eigen::Matrix3d sight_frame(const Eigen::Vector3d& position_m);
// A head's yaw, pitch and roll relative to its line of sight (the roll about it included), and
// the pose they give at `position_m` (the inverse).
struct SightAngles {
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
};
SightAngles sight_angles_of(const HeadPose& pose);
HeadPose pose_from_sight_angles(const Eigen::Vector3d& position_m, const SightAngles& a,
                                PoseQuality quality);

// Yaw, pitch, roll of a rotation in the Pose3 convention R = Rz(yaw)·Ry(−pitch)·Rx(roll).
Eigen::Vector3d ypr_of(const Eigen::Matrix3d& r);
// The rotation and position of a head given camera-relative yaw/pitch/roll and a position in the
// camera body frame (the inverse of update_angles; used by tests and the UDP input's camera frame).
HeadPose pose_from_camera_angles(const Eigen::Vector3d& position_m, double yaw_rad,
                                 double pitch_rad, double roll_rad);

// The head in the room frame: `camera` is the camera body frame's pose in the room.
HeadObservation to_room(const HeadPose& pose, const Pose3& camera, Nanos stamp, double confidence);

}  // namespace eyecontact::vision
