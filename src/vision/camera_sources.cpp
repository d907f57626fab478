#include "eyecontact/vision/camera_sources.hpp"

#include <algorithm>

#include "eyecontact/vision/face_detector.hpp"
#include "eyecontact/vision/landmarks.hpp"

namespace eyecontact::vision {

namespace {
CaptureOptions capture_options(const VisionCameraConfig& c, const std::string& device) {
  CaptureOptions o;
  o.device = device;
  o.width_px = c.width_px;
  o.height_px = c.height_px;
  o.fps = c.fps;
  o.reconnect_interval_s = c.reconnect_interval_s;
  return o;
}
}  // namespace

CameraHeadSource::CameraHeadSource(const Config& config, Clock& clock)
    : camera_config_(config.vision.camera),
      capture_(capture_options(config.vision.camera, config.vision.camera.device), clock),
      tracker_(HeadTrackerOptions::from_config(config)) {}

bool CameraHeadSource::read(HeadObservation& out, std::chrono::milliseconds timeout) {
  if (!capture_.read(frame_, timeout)) return false;
  if (capture_.stats().reconnects != last_reconnects_) {
    last_reconnects_ = capture_.stats().reconnects;
    tracker_.reset();  // the camera may have moved or the scene changed
  }
  const CameraIntrinsics k =
      camera_intrinsics(camera_config_, frame_.image.cols, frame_.image.rows);
  last_ = tracker_.update(frame_.image, frame_.stamp, k);
  out = last_.observation;
  return true;
}

namespace {
VisionCameraConfig forehead_camera(const VisionConfig& v) {
  VisionCameraConfig c = v.camera;
  c.device = v.fdm.device;
  c.hfov_rad = v.fdm.hfov_rad;
  c.fx_px = c.fy_px = c.cx_px = c.cy_px = 0.0;  // the calibration is the person camera's
  return c;
}
}  // namespace

ForeheadFdm::ForeheadFdm(const Config& config, Clock& clock)
    : camera_config_(forehead_camera(config.vision)),
      capture_(capture_options(camera_config_, camera_config_.device), clock),
      detector_(config.vision) {}

bool ForeheadFdm::read(FdmObservation& out, std::chrono::milliseconds timeout) {
  if (!capture_.read(frame_, timeout)) return false;
  if (capture_.stats().reconnects != last_reconnects_) {
    last_reconnects_ = capture_.stats().reconnects;
    detector_.reset();
  }
  const CameraIntrinsics k =
      camera_intrinsics(camera_config_, frame_.image.cols, frame_.image.rows);
  out = detector_.update(frame_.image, frame_.stamp, k);
  return true;
}

std::vector<std::string> models_in_use(const Config& c) {
  std::vector<std::string> keys;
  const auto add = [&keys](const AnalyzerOptions& o) {
    for (std::string& k : models_of(o))
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(std::move(k));
  };
  if (camera_head_configured(c)) add(AnalyzerOptions::head(c.vision));
  if (fdm_configured(c)) add(AnalyzerOptions::fdm(c.vision));
  return keys;
}

std::shared_ptr<const void> preload_models(const Config& c) {
  const std::vector<std::string> keys = models_in_use(c);
  if (std::find(keys.begin(), keys.end(), "dlib68") == keys.end()) return nullptr;
  return preload_dlib68(
      resolve_model_path(c.vision.models.dlib68, "vision.models.dlib68", c.vision.models.config_dir));
}

}  // namespace eyecontact::vision
