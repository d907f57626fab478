#include "eyecontact/vision/head_truth.hpp"

#include <cmath>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "eyecontact/vision/head_pose.hpp"

namespace eyecontact::vision {

namespace {
const Eigen::Matrix3d kCvToBody = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
}

struct ArucoMarkerTracker::Impl {
  ArucoOptions options;
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::DetectorParameters> params;
};

ArucoMarkerTracker::ArucoMarkerTracker(const ArucoOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->dictionary = cv::aruco::getPredefinedDictionary(options.dictionary);
  impl_->params = cv::aruco::DetectorParameters::create();
  impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
}

ArucoMarkerTracker::~ArucoMarkerTracker() = default;

MarkerPose ArucoMarkerTracker::detect(const cv::Mat& image, const CameraIntrinsics& k) {
  MarkerPose out;
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(image, impl_->dictionary, corners, ids, impl_->params);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != impl_->options.marker_id) continue;
    // The marker's corners in its own frame (x right, y up, z out of the marker), in the order
    // detectMarkers reports them: top-left, top-right, bottom-right, bottom-left.
    const double h = 0.5 * impl_->options.marker_length_m;
    const std::vector<cv::Point3d> obj{{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    const cv::Matx33d cam(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(obj, corners[i], cam, cv::noArray(), rvec, tvec, false,
                      cv::SOLVEPNP_IPPE_SQUARE))
      continue;
    cv::Mat r_cv;
    cv::Rodrigues(rvec, r_cv);
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    cv::cv2eigen(r_cv, r);
    cv::cv2eigen(tvec, t);
    out.found = true;
    out.rotation = kCvToBody * r;
    out.position_m = kCvToBody * t;
    return out;
  }
  return out;
}

TruthSample HeadTruthEvaluator::add(const MarkerPose& marker, const HeadPose& estimate) {
  TruthSample s;
  s.marker = marker.found;
  if (!marker.found) {
    ++no_marker_;
    return s;
  }
  if (!calibrated_) {
    // The subject faces the camera squarely: the head's rotation is then Rz(π) (types.hpp), and
    // marker_to_head = markerᵀ · Rz(π). Averaged over the calibration frames (quaternion mean).
    const Eigen::Matrix3d frontal = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).matrix();
    Eigen::Quaterniond q(marker.rotation.transpose() * frontal);
    if (quat_sum_.dot(q.coeffs()) < 0.0) q.coeffs() *= -1.0;
    quat_sum_ += q.coeffs();
    s.calibrating = true;
    if (++calibration_seen_ >= calibration_frames_) {
      marker_to_head_ = Eigen::Quaterniond(quat_sum_.normalized()).toRotationMatrix();
      calibrated_ = true;
    }
    return s;
  }
  s.truth.rotation = marker.rotation * marker_to_head_;
  s.truth.position_m = marker.position_m;
  s.truth.quality = PoseQuality::kFine;
  update_angles(s.truth);
  const double yaw_abs = std::abs(rad_to_deg(s.truth.yaw_rad));
  std::size_t bin = 0;
  while (bin < kBinUpperDeg.size() && yaw_abs > kBinUpperDeg[bin]) ++bin;
  if (bin == kBinUpperDeg.size()) {
    ++beyond_;
    return s;
  }
  TruthBin& b = bins_[bin];
  ++b.frames;
  if (estimate.quality != PoseQuality::kNone) {
    ++b.estimated;
    b.yaw_abs_sum_deg += std::abs(rad_to_deg(angle_diff(estimate.yaw_rad, s.truth.yaw_rad)));
    b.pitch_abs_sum_deg += std::abs(rad_to_deg(angle_diff(estimate.pitch_rad, s.truth.pitch_rad)));
    b.roll_abs_sum_deg += std::abs(rad_to_deg(angle_diff(estimate.roll_rad, s.truth.roll_rad)));
  }
  return s;
}

}  // namespace eyecontact::vision
