#include "eyecontact/vision/head_pose.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace eyecontact::vision {

CameraIntrinsics CameraIntrinsics::from_hfov(int width_px, int height_px, double hfov_rad) {
  const double f = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  return CameraIntrinsics{f, f, 0.5 * width_px, 0.5 * height_px};
}
CameraIntrinsics CameraIntrinsics::cropped(double x0_px, double y0_px) const {
  return CameraIntrinsics{fx_px, fy_px, cx_px - x0_px, cy_px - y0_px};
}
CameraIntrinsics CameraIntrinsics::scaled(double s) const {
  return CameraIntrinsics{fx_px * s, fy_px * s, cx_px * s, cy_px * s};
}

namespace {

// MediaPipe canonical mesh vertex (cm; x to the subject's left, y up, z out of the face) in the
// head frame (m; x out of the face, y left, z up).
ModelPoint mp(int index, double x_cm, double y_cm, double z_cm) {
  return ModelPoint{index, Eigen::Vector3d(z_cm * 0.01, x_cm * 0.01, y_cm * 0.01)};
}

// dlib 68 index -> canonical mesh vertex (its index in the comment). Symmetric pairs are
// mirror images, so a mirrored face gives a mirrored pose.
const ModelPoint kDlib68Points[] = {
    mp(8, 0.000000, -9.403378, 4.264492),      // chin                     v152
    mp(17, -5.720968, 4.254584, 2.830852),     // right brow, outer end    v70
    mp(21, -1.220941, 4.142165, 5.106035),     // right brow, inner end    v55
    mp(22, 1.220941, 4.142165, 5.106035),      // left brow, inner end     v285
    mp(26, 5.720968, 4.254584, 2.830852),      // left brow, outer end     v300
    mp(27, 0.000000, 3.271027, 5.236015),      // nasion                   v168
    mp(30, 0.000000, -1.126865, 7.475604),     // nose tip                 v1
    mp(31, -1.405627, -1.714196, 5.241087),    // right ala                v98
    mp(33, 0.000000, -2.089024, 6.058267),     // subnasale                v2
    mp(35, 1.405627, -1.714196, 5.241087),     // left ala                 v327
    mp(36, -4.445859, 2.663991, 3.173422),     // right eye, outer corner  v33
    mp(39, -1.856432, 2.585245, 3.757904),     // right eye, inner corner  v133
    mp(42, 1.856432, 2.585245, 3.757904),      // left eye, inner corner   v362
    mp(45, 4.445859, 2.663991, 3.173422),      // left eye, outer corner   v263
    mp(48, -2.456206, -4.342621, 4.283884),    // mouth, right corner      v61
    mp(54, 2.456206, -4.342621, 4.283884),     // mouth, left corner       v291
};

// BlazeFace keypoints: eye centres = mean of the eye corners, mouth = mean of v13/v14,
// ears = the mesh's contour at the tragion (v234/v454).
const ModelPoint kBlazePoints[] = {
    mp(0, -3.151146, 2.624618, 3.465663),   // right eye
    mp(1, 3.151146, 2.624618, 3.465663),    // left eye
    mp(2, 0.000000, -1.126865, 7.475604),   // nose tip
    mp(3, 0.000000, -4.268418, 5.312118),   // mouth centre
    mp(4, -7.664182, 0.673132, -2.435867),  // right ear tragion
    mp(5, 7.664182, 0.673132, -2.435867),   // left ear tragion
};

// OpenCV camera (x right, y down, z forward) -> camera body (x forward, y left, z up).
const Eigen::Matrix3d kCvToBody = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();

Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }

template <std::size_t N>
HeadPose solve(std::span<const ModelPoint> model, const std::array<cv::Point2f, N>& image_points,
               const CameraIntrinsics& k, PoseQuality quality) {
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  obj.reserve(model.size());
  img.reserve(model.size());
  for (const ModelPoint& p : model) {
    obj.emplace_back(p.head_m.x(), p.head_m.y(), p.head_m.z());
    img.emplace_back(image_points[static_cast<std::size_t>(p.index)]);
  }
  const cv::Matx33d cam(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  cv::Mat rvec, tvec;
  HeadPose pose;
  bool ok = false;
  try {
    ok = cv::solvePnP(obj, img, cam, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) return pose;
  std::vector<cv::Point2d> reproj;
  cv::projectPoints(obj, rvec, tvec, cam, cv::noArray(), reproj);
  double sq = 0.0;
  for (std::size_t i = 0; i < img.size(); ++i) {
    const cv::Point2d d = reproj[i] - img[i];
    sq += d.dot(d);
  }
  cv::Mat r_cv;
  cv::Rodrigues(rvec, r_cv);
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(r_cv, r);
  cv::cv2eigen(tvec, t);
  pose.rotation = kCvToBody * r;
  pose.position_m = kCvToBody * t;
  if (pose.position_m.x() <= 0.0) return HeadPose{};  // behind the camera: a degenerate fit
  pose.quality = quality;
  pose.reprojection_px = std::sqrt(sq / static_cast<double>(img.size()));
  update_angles(pose);
  return pose;
}

}  // namespace

std::span<const ModelPoint> dlib68_model_points() { return kDlib68Points; }
std::span<const ModelPoint> blazeface_model_points() { return kBlazePoints; }

Eigen::Vector3d ypr_of(const Eigen::Matrix3d& r) {
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const double pitch = std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  return {yaw, pitch, roll};
}

void update_angles(HeadPose& pose) {
  // Facing the camera squarely = the head rotated by π about the camera's z axis.
  const Eigen::Vector3d rel = ypr_of(rot_z(-kPi) * pose.rotation);
  pose.yaw_rad = rel.x();
  pose.pitch_rad = rel.y();
  pose.roll_rad = rel.z();
  const SightAngles s = sight_angles_of(pose);
  pose.sight_yaw_rad = s.yaw_rad;
  pose.sight_pitch_rad = s.pitch_rad;
}

Eigen::Matrix3d sight_frame(const Eigen::Vector3d& position_m) {
  const Eigen::Vector3d d = -position_m;
  return rot_z(direction_yaw_rad(d)) * rot_y(-direction_pitch_rad(d));
}

SightAngles sight_angles_of(const HeadPose& pose) {
  const Eigen::Vector3d s = ypr_of(sight_frame(pose.position_m).transpose() * pose.rotation);
  return SightAngles{s.x(), s.y(), s.z()};
}

HeadPose pose_from_sight_angles(const Eigen::Vector3d& position_m, const SightAngles& a,
                                PoseQuality quality) {
  HeadPose p;
  p.rotation = sight_frame(position_m) *
               Pose3::from_ypr(Eigen::Vector3d::Zero(), a.yaw_rad, a.pitch_rad, a.roll_rad)
                   .transform.linear();
  p.position_m = position_m;
  p.quality = quality;
  update_angles(p);
  return p;
}

HeadPose pose_from_camera_angles(const Eigen::Vector3d& position_m, double yaw_rad,
                                 double pitch_rad, double roll_rad) {
  HeadPose p;
  p.rotation = rot_z(kPi) * Pose3::from_ypr(Eigen::Vector3d::Zero(), yaw_rad, pitch_rad, roll_rad)
                                .transform.linear();
  p.position_m = position_m;
  p.quality = PoseQuality::kFine;
  update_angles(p);
  return p;
}

HeadPose solve_pose_68(const std::array<cv::Point2f, 68>& landmarks, const CameraIntrinsics& k) {
  return solve(dlib68_model_points(), landmarks, k, PoseQuality::kFine);
}

HeadPose solve_pose_keypoints(const std::array<cv::Point2f, kBlazeKeypoints>& keypoints,
                              const CameraIntrinsics& k) {
  return solve(blazeface_model_points(), keypoints, k, PoseQuality::kCoarse);
}

HeadPose profile_pose(const FaceBox& box, const CameraIntrinsics& k, double yaw_rad) {
  // A head seen in profile is about 0.2 m from nose to the back; the cascade's box covers about
  // that much.
  constexpr double kProfileWidthM = 0.2;
  const double z = k.fx_px * kProfileWidthM / std::max(1.0f, box.box.width);
  const double u = box.box.x + 0.5 * box.box.width, v = box.box.y + 0.5 * box.box.height;
  const Eigen::Vector3d cv_point((u - k.cx_px) / k.fx_px * z, (v - k.cy_px) / k.fy_px * z, z);
  // OpenCV's profile cascade is trained on faces turned toward the image's left: for a person
  // facing the camera that is a turn to their right (negative yaw); the mirrored pass is the
  // other side.
  const double yaw = box.profile_mirrored ? yaw_rad : -yaw_rad;
  HeadPose p = pose_from_camera_angles(kCvToBody * cv_point, yaw, 0.0, 0.0);
  p.quality = PoseQuality::kCoarse;
  return p;
}

HeadObservation to_room(const HeadPose& pose, const Pose3& camera, Nanos stamp, double confidence) {
  HeadObservation o;
  o.stamp = stamp;
  o.visible = pose.quality != PoseQuality::kNone;
  if (!o.visible) return o;
  const Eigen::Vector3d p = camera.transform * pose.position_m;
  const Eigen::Vector3d ypr = ypr_of(camera.transform.linear() * pose.rotation);
  o.x_m = p.x();
  o.y_m = p.y();
  o.z_m = p.z();
  o.yaw_rad = ypr.x();
  o.pitch_rad = ypr.y();
  o.roll_rad = ypr.z();
  o.confidence = confidence;
  return o;
}

}  // namespace eyecontact::vision
