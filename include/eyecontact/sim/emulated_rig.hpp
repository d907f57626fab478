#pragma once
// The simulated lab in real time (`eyecontactd --sim`): the URG-04LX and PTU-D46 emulators on
// pseudo-terminals in the session folder (laser.pty, ptu.pty), driven by the robot's own drivers
// over real SCIP 2.0 and PTU-D46 bytes; the virtual participant (LabRig) as the head input and
// the FDM, watching the emulated unit's head; the planned device faults (`--sim-fault`) carried
// out on the emulators.

#include <filesystem>
#include <memory>
#include <vector>

#include "eyecontact/sim/fault_plan.hpp"
#include "eyecontact/sim/lab.hpp"

namespace eyecontact {

namespace scip {
class UrgEmulator;
}
namespace ptu {
class PtuEmulator;
}
class FaultInjector;

class EmulatedRig final : public LabRig {
 public:
  // Starts the emulators (throws when a pty cannot be made); `faults` start with attach().
  EmulatedRig(const Config& config, const std::filesystem::path& session_folder, Clock& clock,
              std::vector<sim::PlannedFault> faults = {});
  ~EmulatedRig() override;

  RunMode mode() override;
  std::string describe() const override;
  void attach(Channels& channels, RecordSink* records, Nanos origin) override;
  void end_faults() override;
  void stop() override;

  ptu::PtuEmulator& ptu_emulator() { return *ptu_emulator_; }

 private:
  Clock& clock_;
  std::vector<sim::PlannedFault> faults_;
  std::unique_ptr<scip::UrgEmulator> laser_emulator_;
  std::unique_ptr<ptu::PtuEmulator> ptu_emulator_;
  std::unique_ptr<FaultInjector> injector_;
};

}  // namespace eyecontact
