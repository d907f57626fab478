#pragma once
// FDM (paper §4.3): "a face looks at me" on the robot's forehead camera. A frame is frontal when
// the detector finds a face whose pose, relative to the line of sight to the camera, has |yaw| and
// |pitch| within vision.fdm.max_yaw_deg / max_pitch_deg (with the haar/lbp detector and no
// landmarks: a frontal-cascade hit, as in the paper). The verdict is debounced: on_frames frontal
// frames in a row switch it on, off_frames others switch it off.

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/vision/face_analyzer.hpp"

namespace eyecontact::vision {

// Hysteresis over frames. Pure.
class FrontalDebouncer {
 public:
  FrontalDebouncer(int on_frames, int off_frames) : on_(on_frames), off_(off_frames) {}
  // Feeds one frame's raw verdict; returns the debounced state.
  bool update(bool frontal) {
    if (frontal == state_) {
      run_ = 0;
    } else if (++run_ >= (state_ ? off_ : on_)) {
      state_ = frontal;
      run_ = 0;
    }
    return state_;
  }
  bool state() const { return state_; }
  void reset() { state_ = false; run_ = 0; }

 private:
  int on_, off_;
  bool state_ = false;
  int run_ = 0;
};

struct FdmObservation {
  Nanos stamp{0};
  bool looking = false;    // debounced: a face looks at the robot
  bool changed = false;    // `looking` differs from the previous frame (a `gaze` record)
  bool frontal_raw = false;
  std::uint8_t faces = 0;
  double sight_yaw_rad = 0.0, sight_pitch_rad = 0.0;  // of the most frontal face
  double confidence = 0.0;                             // … and its confidence (0: no pose)
};

// The functional core of the FDM: one frame in, the debounced verdict out. One thread.
class FrontalFaceDetector {
 public:
  explicit FrontalFaceDetector(const VisionConfig& v);  // loads the models (ModelError)
  FdmObservation update(const cv::Mat& frame, Nanos stamp, const CameraIntrinsics& k);
  FaceAnalyzer& analyzer() { return analyzer_; }
  const FaceAnalyzer& analyzer() const { return analyzer_; }
  // Forget the verdict (a camera that was reconnected): "not looking" until on_frames again.
  void reset() { debouncer_.reset(); }

 private:
  FaceAnalyzer analyzer_;
  FrontalDebouncer debouncer_;
};

}  // namespace eyecontact::vision
