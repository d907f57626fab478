#pragma once
// The simulated lab in lockstep (`eyecontactd --sim --fast`): the robot's drivers talk to the
// URG-04LX and PTU-D46 models in-process (serial::ModelLink), each device on its own DeviceClock
// following the session's virtual clock; the virtual participant as in EmulatedRig. One thread
// steps everything, as fast as the CPU goes; a seed gives the same record byte for byte. No
// device faults (their timing is the emulators').

#include <filesystem>
#include <memory>

#include "eyecontact/sim/lab.hpp"

namespace eyecontact {

namespace scip {
class UrgModel;
}
namespace ptu {
class PtuModel;
}

// The lockstep rig's clocks, a base of their own so that they exist before the lab (the
// participant's world keeps the session clock).
struct LockstepClocks {
  VirtualClock clock;
  DeviceClock laser_clock{clock}, ptu_clock{clock};
};

class LockstepRig final : private LockstepClocks, public LabRig {
 public:
  LockstepRig(const Config& config, const std::filesystem::path& session_folder);
  ~LockstepRig() override;

  RunMode mode() override;
  std::string describe() const override;

 private:
  std::unique_ptr<scip::UrgModel> urg_model_;
  std::unique_ptr<ptu::PtuModel> ptu_model_;
};

}  // namespace eyecontact
