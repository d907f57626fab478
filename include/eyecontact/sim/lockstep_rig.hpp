#pragma once
// The simulated lab in lockstep (`eyecontactd --sim --fast`): the robot's drivers talk to the
// URG-04LX and PTU-D46 models in-process (serial::ModelLink), each device on its own DeviceClock
// following the session's virtual clock; the virtual participant as in EmulatedRig. One thread
// steps everything, as fast as the CPU goes; a seed gives the same record byte for byte. No
// device faults (their timing is the emulators').

#include <filesystem>
#include <memory>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/runtime/device_drivers.hpp"
#include "eyecontact/runtime/rig.hpp"

namespace eyecontact {

namespace scip {
class UrgModel;
}
namespace ptu {
class PtuModel;
}
class SharedScene;
class SimWorld;

class LockstepRig final : public Rig {
 public:
  LockstepRig(const Config& config, const std::filesystem::path& session_folder);
  ~LockstepRig() override;

  RunMode mode() override;
  Components components() override;
  std::array<const DeviceHealth*, kWatchedDevices> health() const override;
  std::string describe() const override;
  bool bring_up_ptu(Nanos budget) override { return drivers_->bring_up_ptu(budget); }
  const ptu::PtuDriver* ptu_driver() const override { return drivers_->ptu(); }
  void attach(Channels& channels, RecordSink* records, Nanos origin) override;
  void stop() override;

  SimWorld& world() { return *world_; }

 private:
  VirtualClock clock_;
  DeviceClock laser_clock_{clock_}, ptu_clock_{clock_};
  std::unique_ptr<SharedScene> scene_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<scip::UrgModel> urg_model_;
  std::unique_ptr<ptu::PtuModel> ptu_model_;
  std::unique_ptr<DeviceDrivers> drivers_;
};

}  // namespace eyecontact
