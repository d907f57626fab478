#pragma once
// The simulated lab, as both simulated rigs build it: the room the URG-04LX sees (walls, and the
// participant's body ellipse once the virtual participant moves it), the PTU-D46-17 the robot
// head turns on (sim.ptu_step_mode, sim.ptu_accel_deg_s2, sim.homing_s), and LabRig, what
// EmulatedRig (ptys, real time) and LockstepRig (in-process models, virtual clock) share: the
// virtual participant's world as the head input and FDM, and the robot's drivers on whatever
// links the rig gives them.

#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/runtime/device_drivers.hpp"
#include "eyecontact/runtime/rig.hpp"

namespace eyecontact {

class SharedScene;
class SimWorld;

namespace sim {

scip::RoomSceneConfig lab_room_scene(const Config& c);
ptu::Params lab_ptu_params(const Config& c);
// Radians per position of a unit's pan axis: how the participant's view reads the unit's state.
double pan_rad_per_pos(const ptu::Params& p);

}  // namespace sim

class LabRig : public Rig {
 public:
  ~LabRig() override;

  Components components() override;
  std::array<const DeviceHealth*, kWatchedDevices> health() const override;
  bool bring_up_ptu(Nanos budget) override { return drivers_->bring_up_ptu(budget); }
  const ptu::PtuDriver* ptu_driver() const override { return drivers_->ptu(); }
  // The participant's world reads what the speaker and the eye display report and publishes
  // the FDM's verdict; its truth records go to `records`.
  void attach(Channels& channels, RecordSink* records, Nanos origin) override;
  void stop() override;

  SimWorld& world() { return *world_; }

 protected:
  // The scene and the participant's world, stepped on `clock` (the rig's session clock).
  LabRig(const Config& config, Clock& clock);
  // The drivers on the links the rig made (after its devices exist).
  void connect(const Config& config, const std::filesystem::path& folder,
               DeviceDrivers::Line laser, DeviceDrivers::Line ptu);

  std::unique_ptr<SharedScene> scene_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<DeviceDrivers> drivers_;
};

}  // namespace eyecontact
