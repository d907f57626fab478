#pragma once
// The thin shells that put a camera in front of the functional cores:
//  - CameraHeadSource (HDTM): CameraCapture (vision.camera) + HeadTracker → HeadObservations in
//    the room frame. A HeadSource: the camera-capture thread calls read() in a loop.
//  - ForeheadFdm (FDM): CameraCapture (vision.fdm.device) + FrontalFaceDetector → FdmObservations.
//    Its own thread (or the same camera-capture thread, alternating) calls read().
// Both load their models in the constructor (ModelError with an actionable message) and never
// throw afterwards; a camera that vanishes is reopened (CameraCapture).

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/vision/camera_capture.hpp"
#include "eyecontact/vision/frontal_face.hpp"
#include "eyecontact/vision/head_source.hpp"
#include "eyecontact/vision/head_tracker.hpp"

namespace eyecontact::vision {

class CameraHeadSource final : public HeadSource {
 public:
  CameraHeadSource(const Config& config, Clock& clock);
  // One frame: waits up to `timeout` for it, tracks the head, fills `out` (visible = false when
  // no head). False when no frame came.
  bool read(HeadObservation& out, std::chrono::milliseconds timeout) override;
  const CaptureStats& capture_stats() const { return capture_.stats(); }
  const DeviceHealth& health() const { return capture_.health(); }
  bool finished() const { return capture_.finished(); }
  // The last frame's details (faces, ROI), for logs and debugging.
  const HeadFrame& last() const { return last_; }
  // The models its tracker loaded (keys under vision.models).
  const std::vector<std::string>& models() const { return tracker_.analyzer().models(); }

 private:
  VisionCameraConfig camera_config_;
  CameraCapture capture_;
  HeadTracker tracker_;
  CapturedFrame frame_;
  HeadFrame last_;
  std::uint64_t last_reconnects_ = 0;
};

class ForeheadFdm {
 public:
  ForeheadFdm(const Config& config, Clock& clock);
  // One frame: waits up to `timeout` for it and runs the detector. False when no frame came.
  // After a reconnect the debounced verdict starts again from "not looking".
  bool read(FdmObservation& out, std::chrono::milliseconds timeout);
  // Opens the camera now (CameraCapture::connect), for a start-up check.
  bool connect() { return capture_.connect(); }
  const CaptureStats& capture_stats() const { return capture_.stats(); }
  const DeviceHealth& health() const { return capture_.health(); }
  bool finished() const { return capture_.finished(); }
  const std::string& device() const { return camera_config_.device; }
  // The models its detector loaded (keys under vision.models).
  const std::vector<std::string>& models() const { return detector_.analyzer().models(); }

 private:
  VisionCameraConfig camera_config_;
  CameraCapture capture_;
  FrontalFaceDetector detector_;
  CapturedFrame frame_;
  std::uint64_t last_reconnects_ = 0;
};

// The models the robot daemon loads for this config (keys under vision.models, each once, in load
// order): the head tracker's (models_of(AnalyzerOptions::head)) with a person camera
// (camera_head_configured, core/config.hpp), then the FDM's (models_of(AnalyzerOptions::fdm)). Empty without either: no vision model is loaded.
std::vector<std::string> models_in_use(const Config& config);

// Loads ahead of time the one slow model that CameraHeadSource and ForeheadFdm would load —
// dlib's 68-point predictor, 100 MB, ≈0.6–0.9 s here — and keeps it in memory while the handle
// lives, so that making them later (the daemon's Devices, after the session clock has started)
// costs only BlazeFace and the cascades (≈30 ms). Null when models_in_use has no dlib68 (no
// person camera and no FDM, or vision.landmarks: keypoints).
// Throws ModelError like the sources would.
std::shared_ptr<const void> preload_models(const Config& config);

}  // namespace eyecontact::vision
