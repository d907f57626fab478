#include "eyecontact/vision/frontal_face.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact::vision {

FrontalFaceDetector::FrontalFaceDetector(const VisionConfig& v)
    : analyzer_(AnalyzerOptions::fdm(v)), debouncer_(v.fdm.on_frames, v.fdm.off_frames) {}

FdmObservation FrontalFaceDetector::update(const cv::Mat& frame, Nanos stamp,
                                           const CameraIntrinsics& k) {
  FdmObservation o;
  o.stamp = stamp;
  const std::vector<FaceResult> faces = analyzer_.analyze(frame, k);
  o.faces = static_cast<std::uint8_t>(std::min<std::size_t>(faces.size(), 255));
  double best = 1e9;
  for (const FaceResult& f : faces) {
    o.frontal_raw = o.frontal_raw || f.frontal;
    const double off = std::hypot(f.pose.sight_yaw_rad, f.pose.sight_pitch_rad);
    if (f.pose.quality != PoseQuality::kNone && off < best) {
      best = off;
      o.sight_yaw_rad = f.pose.sight_yaw_rad;
      o.sight_pitch_rad = f.pose.sight_pitch_rad;
      o.confidence = f.confidence;
    }
  }
  const bool before = debouncer_.state();
  o.looking = debouncer_.update(o.frontal_raw);
  o.changed = o.looking != before;
  return o;
}

}  // namespace eyecontact::vision
