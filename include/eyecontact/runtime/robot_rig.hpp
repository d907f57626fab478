#pragma once
// The robot: the URG-04LX and PTU-D46 on their serial ports (or an Ethernet URG), the person
// camera's head tracker or head poses over UDP from another tracker (vision.source), and the FDM
// on the forehead camera (vision.fdm.device), whose thread publishes into the session's gaze
// channel once attached. The vision models the configuration uses are loaded here, before the
// session clock starts; nothing of the simulation is linked.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/runtime/device_drivers.hpp"
#include "eyecontact/runtime/rig.hpp"
#include "eyecontact/vision/head_source.hpp"

namespace eyecontact {

namespace vision {
class ForeheadGazeSource;
}

class RobotRig final : public Rig {
 public:
  // Takes both serial ports (a busy one throws std::runtime_error naming the port and its
  // owner's PID), opens the head input and the FDM and loads their models (a missing model, an
  // unbindable port, a camera that cannot be the FDM's throws): the daemon refuses to start.
  RobotRig(const Config& config, const std::filesystem::path& session_folder, Clock& clock);
  ~RobotRig() override;

  RunMode mode() override;
  Components components() override;
  std::array<const DeviceHealth*, kWatchedDevices> health() const override;
  std::string describe() const override;
  std::vector<std::string> vision_models() const override { return vision_models_; }
  bool bring_up_ptu(Nanos budget) override { return drivers_->bring_up_ptu(budget); }
  const ptu::PtuDriver* ptu_driver() const override { return drivers_->ptu(); }
  // Starts the FDM's thread, publishing into channels.gaze (no-op without an FDM).
  void attach(Channels& channels, RecordSink* records, Nanos origin) override;
  void stop() override;

  // The FDM, null when there is none (tests, stats).
  const vision::ForeheadGazeSource* gaze_source() const { return gaze_.get(); }

 private:
  Clock& clock_;
  std::shared_ptr<const void> model_cache_;  // keeps the preloaded models for the session
  std::unique_ptr<DeviceDrivers> drivers_;
  std::unique_ptr<HeadSource> head_;
  std::unique_ptr<vision::ForeheadGazeSource> gaze_;
  std::string head_kind_;
  std::vector<std::string> vision_models_;
  const DeviceHealth* camera_health_ = nullptr;
};

}  // namespace eyecontact
