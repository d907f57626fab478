#pragma once
// The simulated lab in real time (`eyecontactd --sim`): the URG-04LX and PTU-D46 emulators on
// pseudo-terminals in the session folder (laser.pty, ptu.pty), driven by the robot's own drivers
// over real SCIP 2.0 and PTU-D46 bytes; the virtual participant (SimWorld) as the head input and
// the FDM; the planned device faults (`--sim-fault`) carried out on the emulators.

#include <filesystem>
#include <memory>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/runtime/device_drivers.hpp"
#include "eyecontact/runtime/rig.hpp"
#include "eyecontact/sim/fault_plan.hpp"

namespace eyecontact {

namespace scip {
class UrgEmulator;
}
namespace ptu {
class PtuEmulator;
}
class FaultInjector;
class SharedScene;
class SimWorld;

class EmulatedRig final : public Rig {
 public:
  // Starts the emulators (throws when a pty cannot be made); `faults` start with attach().
  EmulatedRig(const Config& config, const std::filesystem::path& session_folder, Clock& clock,
              std::vector<sim::PlannedFault> faults = {});
  ~EmulatedRig() override;

  RunMode mode() override;
  Components components() override;
  std::array<const DeviceHealth*, kWatchedDevices> health() const override;
  std::string describe() const override;
  bool bring_up_ptu(Nanos budget) override { return drivers_->bring_up_ptu(budget); }
  const ptu::PtuDriver* ptu_driver() const override { return drivers_->ptu(); }
  void attach(Channels& channels, RecordSink* records, Nanos origin) override;
  void end_faults() override;
  void stop() override;

  SimWorld& world() { return *world_; }
  ptu::PtuEmulator& ptu_emulator() { return *ptu_emulator_; }

 private:
  Clock& clock_;
  std::vector<sim::PlannedFault> faults_;
  std::unique_ptr<SharedScene> scene_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<scip::UrgEmulator> laser_emulator_;
  std::unique_ptr<ptu::PtuEmulator> ptu_emulator_;
  std::unique_ptr<DeviceDrivers> drivers_;
  std::unique_ptr<FaultInjector> injector_;
};

}  // namespace eyecontact
