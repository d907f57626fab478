#pragma once
// Recorded ground truth for the head pose (docs/vision.md: how a lab records it). An ArUco
// marker (cv::aruco) is fixed rigidly on a headband, above the eyebrows, facing forward. Its pose
// in every frame, after removing the constant marker↔head rotation, is the head's true rotation.
// That offset is calibrated from the first frames, during which the subject looks straight into
// the camera (the recording protocol). HeadTruthEvaluator then compares the tracker's yaw, pitch
// and roll with the truth, per |true yaw| bin: 0–30°, 30–60°, 60–90° (never one pooled number).
// Pure: frames and poses in, numbers out.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "eyecontact/vision/types.hpp"

namespace eyecontact::vision {

struct ArucoOptions {
  int dictionary = 0;            // cv::aruco::PREDEFINED_DICTIONARY_NAME; 0 = DICT_4X4_50
  int marker_id = 0;
  double marker_length_m = 0.08; // printed side length of the black square
};

struct MarkerPose {
  bool found = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // marker axes in the camera body frame
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

class ArucoMarkerTracker {
 public:
  explicit ArucoMarkerTracker(const ArucoOptions& options);
  ~ArucoMarkerTracker();
  MarkerPose detect(const cv::Mat& image, const CameraIntrinsics& k);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TruthBin {
  std::uint64_t frames = 0;        // frames with a marker in this bin
  std::uint64_t estimated = 0;     // … of which the tracker reported a pose
  double yaw_abs_sum_deg = 0.0, pitch_abs_sum_deg = 0.0, roll_abs_sum_deg = 0.0;
  double mae_yaw_deg() const { return estimated ? yaw_abs_sum_deg / static_cast<double>(estimated) : 0.0; }
  double mae_pitch_deg() const { return estimated ? pitch_abs_sum_deg / static_cast<double>(estimated) : 0.0; }
  double mae_roll_deg() const { return estimated ? roll_abs_sum_deg / static_cast<double>(estimated) : 0.0; }
};

struct TruthSample {
  bool calibrating = false;
  bool marker = false;
  HeadPose truth;  // when marker && !calibrating
};

class HeadTruthEvaluator {
 public:
  static constexpr std::array<double, 3> kBinUpperDeg{30.0, 60.0, 90.0};
  explicit HeadTruthEvaluator(int calibration_frames = 30) : calibration_frames_(calibration_frames) {}
  // One frame: the marker's pose and the tracker's estimate (quality kNone = no estimate).
  TruthSample add(const MarkerPose& marker, const HeadPose& estimate);
  const std::array<TruthBin, 3>& bins() const { return bins_; }
  std::uint64_t beyond_90() const { return beyond_; }
  std::uint64_t frames_without_marker() const { return no_marker_; }
  bool calibrated() const { return calibrated_; }

 private:
  int calibration_frames_;
  int calibration_seen_ = 0;
  Eigen::Vector4d quat_sum_ = Eigen::Vector4d::Zero();
  bool calibrated_ = false;
  Eigen::Matrix3d marker_to_head_ = Eigen::Matrix3d::Identity();
  std::array<TruthBin, 3> bins_{};
  std::uint64_t beyond_ = 0, no_marker_ = 0;
};

}  // namespace eyecontact::vision
