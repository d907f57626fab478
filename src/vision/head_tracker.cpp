#include "eyecontact/vision/head_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "eyecontact/vision/head_pose.hpp"

namespace eyecontact::vision {

HeadTrackerOptions HeadTrackerOptions::from_config(const Config& c) {
  HeadTrackerOptions o;
  o.analyzer = AnalyzerOptions::head(c.vision);
  o.roi_scale = c.vision.roi_scale;
  o.hold_frames = c.vision.hold_frames;
  o.filter_min_cutoff_hz = c.vision.filter_min_cutoff_hz;
  o.filter_beta = c.vision.filter_beta;
  o.camera = camera_pose_in_room(c);
  return o;
}

Pose3 camera_pose_in_room(const Config& c) {
  return Pose3::from_ypr(
      Eigen::Vector3d(c.frames.camera.x_m, c.frames.camera.y_m, c.frames.camera_height_m),
      c.frames.camera.yaw_rad, c.vision.camera.pitch_rad, 0.0);
}

CameraIntrinsics camera_intrinsics(const VisionCameraConfig& c, int width_px, int height_px) {
  CameraIntrinsics k = CameraIntrinsics::from_hfov(width_px, height_px, c.hfov_rad);
  if (c.fx_px > 0.0) k.fx_px = k.fy_px = c.fx_px;
  if (c.fy_px > 0.0) k.fy_px = c.fy_px;
  if (c.cx_px > 0.0) k.cx_px = c.cx_px;
  if (c.cy_px > 0.0) k.cy_px = c.cy_px;
  return k;
}

HeadTracker::HeadTracker(const HeadTrackerOptions& options)
    : options_(options),
      analyzer_(options.analyzer),
      yaw_(options.filter_min_cutoff_hz, options.filter_beta),
      pitch_(options.filter_min_cutoff_hz, options.filter_beta),
      roll_(options.filter_min_cutoff_hz, options.filter_beta),
      x_(options.filter_min_cutoff_hz, options.filter_beta),
      y_(options.filter_min_cutoff_hz, options.filter_beta),
      z_(options.filter_min_cutoff_hz, options.filter_beta) {}

void HeadTracker::reset() {
  last_box_.reset();
  misses_ = 0;
  for (OneEuroFilter* f : {&yaw_, &pitch_, &roll_, &x_, &y_, &z_}) f->reset();
}

HeadPose HeadTracker::filter(const HeadPose& raw, Nanos stamp) {
  // Angles are unwrapped against the filtered value so that ±π is no step.
  const auto angle = [stamp](OneEuroFilter& f, double a) {
    return f.primed() ? f(f.value() + angle_diff(a, f.value()), stamp) : f(a, stamp);
  };
  const double yaw = angle(yaw_, raw.yaw_rad);
  const double pitch = angle(pitch_, raw.pitch_rad);
  const double roll = angle(roll_, raw.roll_rad);
  const Eigen::Vector3d p(x_(raw.position_m.x(), stamp), y_(raw.position_m.y(), stamp),
                          z_(raw.position_m.z(), stamp));
  HeadPose out = pose_from_camera_angles(p, wrap_angle(yaw), pitch, wrap_angle(roll));
  out.quality = raw.quality;
  out.reprojection_px = raw.reprojection_px;
  return out;
}

HeadFrame HeadTracker::update(const cv::Mat& frame, Nanos stamp, const CameraIntrinsics& k) {
  HeadFrame out;
  out.observation.stamp = stamp;
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  std::optional<cv::Rect2f> target_near;
  if (last_box_) {
    const cv::Rect2f& b = *last_box_;
    const float side = static_cast<float>(options_.roi_scale) * std::max(b.width, b.height);
    const cv::Rect roi = cv::Rect(cv::Rect2f(b.x + 0.5f * b.width - 0.5f * side,
                                             b.y + 0.5f * b.height - 0.5f * side, side, side)) &
                         whole;
    out.roi = roi;
    out.faces = analyzer_.analyze(frame, k, roi);
    if (out.faces.empty()) out.faces = analyzer_.find_profiles(frame, k, roi);
    target_near = b;
  }
  if (out.faces.empty()) {
    out.searched = true;
    out.faces = analyzer_.analyze(frame, k);
  }
  // Drop faces without any pose: the tracker reports poses, the FDM uses detections.
  std::erase_if(out.faces, [](const FaceResult& f) { return f.pose.quality == PoseQuality::kNone; });

  if (!out.faces.empty()) {
    // The target: the face overlapping the last one most (tracking), else the largest.
    if (target_near) {
      const auto best = std::max_element(
          out.faces.begin(), out.faces.end(), [&](const FaceResult& a, const FaceResult& b) {
            return iou(a.detection.box, *target_near) < iou(b.detection.box, *target_near);
          });
      if (iou(best->detection.box, *target_near) > 0.0f) std::rotate(out.faces.begin(), best, best + 1);
    }
    const FaceResult& t = out.faces.front();
    if (misses_ > options_.hold_frames || !last_box_) {
      for (OneEuroFilter* f : {&yaw_, &pitch_, &roll_, &x_, &y_, &z_}) f->reset();
    }
    misses_ = 0;
    last_box_ = t.detection.box;
    out.pose = filter(t.pose, stamp);
    out.observation = to_room(out.pose, options_.camera, stamp, t.confidence);
    last_pose_ = out.pose;
    last_observation_ = out.observation;
    return out;
  }

  ++misses_;
  if (last_box_ && misses_ <= options_.hold_frames) {
    out.held = true;
    out.pose = last_pose_;
    out.observation = last_observation_;
    out.observation.stamp = stamp;
    out.observation.confidence = last_observation_.confidence * std::pow(0.5, misses_);
    return out;
  }
  last_box_.reset();
  out.observation.visible = false;
  return out;
}

}  // namespace eyecontact::vision
