#include "eyecontact/sim/emulated_rig.hpp"

#include "eyecontact/devices/ptu/emulator.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "eyecontact/sim/fault_injector.hpp"
#include "eyecontact/sim/sim_world.hpp"

namespace eyecontact {

EmulatedRig::EmulatedRig(const Config& c, const std::filesystem::path& folder, Clock& clock,
                         std::vector<sim::PlannedFault> faults)
    : LabRig(c, clock), clock_(clock), faults_(std::move(faults)) {
  const std::string laser_port = (folder / "laser.pty").string();
  const std::string ptu_port = (folder / "ptu.pty").string();
  scip::UrgEmulatorConfig ue;
  ue.link_path = laser_port;
  ue.model.seed = c.sim.seed;
  laser_emulator_ = std::make_unique<scip::UrgEmulator>(ue, *scene_, clock);
  laser_emulator_->start();
  ptu::PtuEmulatorOptions pe;
  pe.link_path = ptu_port;
  pe.params = sim::lab_ptu_params(c);
  ptu_emulator_ = std::make_unique<ptu::PtuEmulator>(pe, clock);
  // The participant sees the emulated unit's head move, not what the driver was told.
  const double rad_per_pos = sim::pan_rad_per_pos(pe.params);
  world_->watch_ptu([emulator = ptu_emulator_.get(), rad_per_pos](Nanos) {
    double pos = 0.0, vel = 0.0;
    emulator->state_now(ptu::Axis::kPan, pos, vel);
    return PanReading{pos * rad_per_pos, vel * rad_per_pos};
  });
  // The robot's drivers on the emulators' ptys, opened as the robot opens its ports.
  connect(c, folder,
          {DeviceDrivers::open_port(laser_port, c.devices.laser.baud, "laser"), laser_port, &clock},
          {DeviceDrivers::open_port(ptu_port, c.devices.ptu.baud, "PTU"), ptu_port, &clock});
}

EmulatedRig::~EmulatedRig() { stop(); }

RunMode EmulatedRig::mode() {
  RunMode m;
  m.session_clock = &clock_;
  m.simulated = true;
  return m;
}

std::string EmulatedRig::describe() const {
  return drivers_->describe(" (emulated URG-04LX)", " (emulated PTU-D46)") +
         ", virtual participant (head tracker, FDM) on";
}

void EmulatedRig::attach(Channels& channels, RecordSink* records, Nanos origin) {
  LabRig::attach(channels, records, origin);
  if (!faults_.empty() && !injector_) {
    injector_ = std::make_unique<FaultInjector>(std::move(faults_), laser_emulator_.get(),
                                                ptu_emulator_.get(), clock_, origin, records);
    injector_->start();
  }
}

void EmulatedRig::end_faults() {
  if (injector_) injector_->stop();
}

void EmulatedRig::stop() {
  injector_.reset();  // the emulators come back healthy before the drivers close
  // Drivers first (QT to the laser, link closed), then the emulators they talk to.
  LabRig::stop();
  laser_emulator_.reset();
  ptu_emulator_.reset();
}

}  // namespace eyecontact
