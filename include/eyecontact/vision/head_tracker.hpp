#pragma once
// HDTM: follows the target person's head from frame to frame. Searches the whole frame until a
// face appears, then analyses only a region around the last face (roi_scale × its box), falls
// back to the profile cascade there when the face turns away, holds a lost head for a few frames
// (hold_frames, decaying confidence) and then reports "not visible". The pose is smoothed by a
// One-Euro filter per angle and coordinate and brought into the room frame with the camera's pose.
// Deterministic: the outputs depend only on the frames and their stamps (no clock, no threads);
// call update() from one thread (the camera-capture thread in the daemon).

#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/one_euro.hpp"

namespace eyecontact::vision {

struct HeadTrackerOptions {
  AnalyzerOptions analyzer = [] {
    AnalyzerOptions a;
    a.fine_tiles_per_frame = AnalyzerOptions::kVideoFineTilesPerFrame;  // video
    return a;
  }();
  // Defaults are the config's (vision.*); from_config() is the one mapping.
  double roi_scale = VisionConfig{}.roi_scale;
  int hold_frames = VisionConfig{}.hold_frames;
  double filter_min_cutoff_hz = VisionConfig{}.filter_min_cutoff_hz;
  double filter_beta = VisionConfig{}.filter_beta;
  Pose3 camera;  // the camera body frame in the room

  static HeadTrackerOptions from_config(const Config& c);
};

// The camera body frame in the room: frames.camera (x, y, yaw), frames.camera_height_m and
// vision.camera.pitch_deg.
Pose3 camera_pose_in_room(const Config& c);
// The person-facing camera's intrinsics for a frame size (calibrated values when given).
CameraIntrinsics camera_intrinsics(const VisionCameraConfig& c, int width_px, int height_px);

struct HeadFrame {
  HeadObservation observation;      // room frame; visible = false when the head is lost
  HeadPose pose;                    // filtered, camera-relative (quality kNone when lost)
  std::vector<FaceResult> faces;    // this frame's raw faces (the target first)
  std::optional<cv::Rect> roi;      // the region analysed, when tracking
  bool searched = false;            // the whole frame was searched
  bool held = false;                // no face this frame: the last pose, held
};

class HeadTracker {
 public:
  explicit HeadTracker(const HeadTrackerOptions& options);  // loads the models (ModelError)
  HeadFrame update(const cv::Mat& frame, Nanos stamp, const CameraIntrinsics& k);
  // Forget the target (a new person, a camera that was reconnected).
  void reset();
  bool tracking() const { return last_box_.has_value(); }
  FaceAnalyzer& analyzer() { return analyzer_; }
  const FaceAnalyzer& analyzer() const { return analyzer_; }

 private:
  HeadPose filter(const HeadPose& raw, Nanos stamp);

  HeadTrackerOptions options_;
  FaceAnalyzer analyzer_;
  std::optional<cv::Rect2f> last_box_;
  HeadPose last_pose_;
  HeadObservation last_observation_;
  int misses_ = 0;
  OneEuroFilter yaw_, pitch_, roll_, x_, y_, z_;
};

}  // namespace eyecontact::vision
