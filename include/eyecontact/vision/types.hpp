#pragma once
// HDTM/FDM value types shared by the detector, the landmarker, the pose solver and the tracker.
//
// Frames (core/geometry.hpp), and the head-pose conventions of the project:
//  - image: pixels, x right, y down (OpenCV).
//  - camera body: x along the optical axis, y to the image's left, z to the image's top — the
//    room frame's axis convention, attached to the camera. FramesConfig::camera (+ height and
//    vision.camera.pitch_deg) places it in the room.
//  - head: x out of the face (the direction the person faces), y to the person's left, z up.
// Angles are radians. Camera-relative angles are zero for a head facing the camera squarely;
// yaw > 0 when the person turns toward their own left, pitch > 0 looking up, roll > 0 when the
// image of the head turns counter-clockwise. Mirroring an image negates yaw and roll.

#include <array>
#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core/types.hpp>

namespace eyecontact::vision {

// BlazeFace's six keypoints, in the model's order ("right" = the person's right).
enum class BlazeKeypoint : std::uint8_t {
  kRightEye = 0, kLeftEye, kNoseTip, kMouth, kRightEar, kLeftEar
};
inline constexpr std::size_t kBlazeKeypoints = 6;

// One detected face in image pixels.
struct FaceBox {
  cv::Rect2f box;
  float score = 0.0f;  // detector confidence 0..1 (cascades: 1 for a hit)
  bool has_keypoints = false;
  std::array<cv::Point2f, kBlazeKeypoints> keypoints{};
  bool profile = false;      // found by the profile cascade (coarse yaw only)
  bool profile_mirrored = false;  // … in the mirrored pass (the face turned the other way)
};

// Pinhole intrinsics of a camera (no distortion: undistort upstream if the lens needs it).
struct CameraIntrinsics {
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;

  // A camera with horizontal field of view hfov and square pixels, principal point at the centre.
  static CameraIntrinsics from_hfov(int width_px, int height_px, double hfov_rad);
  // The same lens seen through a crop starting at (x0, y0) and a resize by `scale`.
  CameraIntrinsics cropped(double x0_px, double y0_px) const;
  CameraIntrinsics scaled(double scale) const;
};

// How much a pose can be trusted.
enum class PoseQuality : std::uint8_t {
  kNone = 0,   // no pose (detection only)
  kCoarse,     // wide-yaw fallback: keypoint geometry or the profile cascade, ±10–20° or worse
  kFine,       // 68 landmarks + PnP, a few degrees near frontal
};

// A head pose relative to one camera.
struct HeadPose {
  PoseQuality quality = PoseQuality::kNone;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // head axes in the camera body frame
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // head (model origin) in camera body
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;   // camera-relative, see above
  // The head's facing relative to the line of sight to the camera: both zero when the person
  // looks straight at the camera wherever they are in the image (what the FDM asks).
  double sight_yaw_rad = 0.0, sight_pitch_rad = 0.0;
  double reprojection_px = 0.0;  // RMS reprojection error of the PnP fit
};

// Everything the pipeline knows about one face in one frame.
struct FaceResult {
  FaceBox detection;
  bool has_landmarks = false;
  std::array<cv::Point2f, 68> landmarks{};  // iBUG 300-W order (dlib)
  HeadPose pose;             // the pose reported (one of the below, or the learned pose)
  HeadPose fit_pose;         // solvePnP on the 68 landmarks (kNone without them)
  HeadPose keypoint_pose;    // solvePnP on BlazeFace's six keypoints (kNone without them)
  double confidence = 0.0;  // 0..1, combines the detector score and the pose quality
  bool frontal = false;     // FDM: |sight yaw| and |sight pitch| within the thresholds
};

}  // namespace eyecontact::vision
