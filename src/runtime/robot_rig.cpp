#include "eyecontact/runtime/robot_rig.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "eyecontact/vision/camera_sources.hpp"
#include "eyecontact/vision/forehead_gaze_source.hpp"
#include "eyecontact/vision/udp_head_source.hpp"
#include "eyecontact/runtime/daemon.hpp"

namespace eyecontact {

RobotRig::RobotRig(const Config& c, const std::filesystem::path& folder, Clock& clock)
    : clock_(clock) {
  // Vision runs on the camera-capture and FDM threads only: no OpenCV pool (run_session says why).
  single_threaded_opencv();
  // dlib's 68-point predictor (100 MB, 0.6–0.9 s) loads before the session clock starts; the
  // camera pipeline and the FDM below then find it in memory.
  model_cache_ = vision::preload_models(c);
  // Both ports are taken before either driver exists, so a busy one refuses the start before a
  // driver has said anything to its device.
  DeviceDrivers::Line laser{nullptr, c.devices.laser.port, &clock};
  DeviceDrivers::Line ptu{nullptr, c.devices.ptu.port, &clock};
  if (laser.name != "none")
    laser.link = DeviceDrivers::open_port(laser.name, c.devices.laser.baud, "laser");
  if (ptu.name != "none") ptu.link = DeviceDrivers::open_port(ptu.name, c.devices.ptu.baud, "PTU");
  drivers_ = std::make_unique<DeviceDrivers>(c, folder, std::move(laser), std::move(ptu));
  // HDTM: the camera pipeline or head poses from another tracker over UDP (vision.source). The
  // vision models are loaded here and only here, each only if the config uses it
  // (vision::models_in_use).
  switch (c.vision.source) {
    case HeadInput::kCamera: {
      if (!camera_head_configured(c)) break;  // vision.camera.device: none
      auto camera = std::make_unique<vision::CameraHeadSource>(c, clock);
      camera_health_ = &camera->health();
      vision_models_ = camera->models();
      head_ = std::move(camera);
      head_kind_ = "camera " + c.vision.camera.device;
      break;
    }
    case HeadInput::kUdp:
      head_ = std::make_unique<vision::UdpHeadSource>(c, clock);
      head_kind_ = fmt::format("UDP {}:{}", c.vision.udp.bind, c.vision.udp.port);
      break;
    case HeadInput::kNone:
      break;
    case HeadInput::kRos2:  // the ROS 2 bridge's head poses: plugged in by run_session
      head_kind_ = "ROS 2 head poses";
      break;
  }
  // FDM: the forehead camera on its own thread (started by attach). A missing model, a camera
  // that cannot be opened or the person camera's device throws: refuse to start.
  if (fdm_configured(c)) {
    gaze_ = std::make_unique<vision::ForeheadGazeSource>(c, clock);
    for (const std::string& m : gaze_->models())
      if (std::find(vision_models_.begin(), vision_models_.end(), m) == vision_models_.end())
        vision_models_.push_back(m);
  }
}

RobotRig::~RobotRig() { stop(); }

RunMode RobotRig::mode() {
  RunMode m;
  m.session_clock = &clock_;
  return m;
}

Components RobotRig::components() {
  Components k;
  drivers_->fill(k);
  k.head = head_.get();
  return k;
}

std::array<const DeviceHealth*, kWatchedDevices> RobotRig::health() const {
  std::array<const DeviceHealth*, kWatchedDevices> h{};
  drivers_->fill(h);
  h[static_cast<std::size_t>(WatchedDevice::kCamera)] = camera_health_;
  if (gaze_) h[static_cast<std::size_t>(WatchedDevice::kFdm)] = &gaze_->health();
  return h;
}

std::string RobotRig::describe() const {
  return fmt::format("{}, {}, {}", drivers_->describe(),
                     head_ ? "head pose from " + head_kind_ : std::string("no head input"),
                     gaze_ ? "FDM on forehead camera " + gaze_->device() : std::string("no FDM"));
}

void RobotRig::attach(Channels& channels, RecordSink*, Nanos) {
  if (gaze_) gaze_->start(channels.gaze);
}

void RobotRig::stop() {
  if (gaze_) gaze_->stop();  // before anything it publishes to goes away
  drivers_->close();
}

}  // namespace eyecontact
