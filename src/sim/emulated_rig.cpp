#include "eyecontact/sim/emulated_rig.hpp"

#include <fmt/format.h>

#include "eyecontact/devices/ptu/conversions.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/ptu/emulator.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "eyecontact/sim/fault_injector.hpp"
#include "eyecontact/sim/lab.hpp"
#include "eyecontact/sim/sim_world.hpp"

namespace eyecontact {

EmulatedRig::EmulatedRig(const Config& c, const std::filesystem::path& folder, Clock& clock,
                         std::vector<sim::PlannedFault> faults)
    : clock_(clock), faults_(std::move(faults)) {
  const std::string laser_port = (folder / "laser.pty").string();
  const std::string ptu_port = (folder / "ptu.pty").string();
  scene_ = std::make_unique<SharedScene>(sim::lab_room_scene(c));
  // The virtual participant moves the person in this scene from the camera-capture thread.
  world_ = std::make_unique<SimWorld>(c, *scene_, clock);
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
  const double rad_per_pos =
      ptu::AxisScale::from_arcsec_per_pos(pe.params.pan.resolution_arcsec_per_pos).rad_per_pos;
  world_->watch_ptu([emulator = ptu_emulator_.get(), rad_per_pos](Nanos) {
    double pos = 0.0, vel = 0.0;
    emulator->state_now(ptu::Axis::kPan, pos, vel);
    return PanReading{pos * rad_per_pos, vel * rad_per_pos};
  });
  // The robot's drivers on the emulators' ptys, opened as the robot opens its ports.
  DeviceDrivers::Line laser{DeviceDrivers::open_port(laser_port, c.devices.laser.baud, "laser"),
                            laser_port, &clock};
  DeviceDrivers::Line ptu{DeviceDrivers::open_port(ptu_port, c.devices.ptu.baud, "PTU"), ptu_port,
                          &clock};
  drivers_ = std::make_unique<DeviceDrivers>(c, folder, std::move(laser), std::move(ptu));
}

EmulatedRig::~EmulatedRig() { stop(); }

RunMode EmulatedRig::mode() {
  RunMode m;
  m.session_clock = &clock_;
  m.simulated = true;
  return m;
}

Components EmulatedRig::components() {
  Components k;
  drivers_->fill(k);
  k.head = world_.get();
  return k;
}

std::array<const DeviceHealth*, kWatchedDevices> EmulatedRig::health() const {
  std::array<const DeviceHealth*, kWatchedDevices> h{};
  drivers_->fill(h);  // the simulated cameras have no health of their own
  return h;
}

std::string EmulatedRig::describe() const {
  return drivers_->describe(" (emulated URG-04LX)", " (emulated PTU-D46)") +
         ", virtual participant (head tracker, FDM) on";
}

void EmulatedRig::attach(Channels& channels, RecordSink* records, Nanos origin) {
  world_->attach(channels.speech_heard, channels.eyes_shown, channels.gaze, records, origin);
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
  if (drivers_) drivers_->close();
  laser_emulator_.reset();
  ptu_emulator_.reset();
}

}  // namespace eyecontact
