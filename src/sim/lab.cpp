#include "eyecontact/sim/lab.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "eyecontact/devices/ptu/conversions.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "eyecontact/sim/sim_world.hpp"

namespace eyecontact::sim {

namespace {

// The simulated person in the laser's own frame, as the emulator's scene wants it.
scip::SceneEllipse person_in_laser_frame(const Config& c) {
  const Eigen::Vector2d p = c.frames.laser.isometry().inverse() * c.sim.person.position();
  scip::SceneEllipse e;
  e.x_m = p.x();
  e.y_m = p.y();
  // The ellipse's a axis runs across the shoulders: 90° from the direction the body faces.
  e.theta_rad = wrap_angle(c.sim.person.yaw_rad - c.frames.laser.yaw_rad + kPi / 2);
  e.a_m = c.body.shoulder_semi_axis_m;
  e.b_m = c.body.depth_semi_axis_m;
  return e;
}

}  // namespace

scip::RoomSceneConfig lab_room_scene(const Config& c) {
  scip::RoomSceneConfig room;
  room.width_m = c.sim.room_width_m;
  room.depth_m = c.sim.room_depth_m;
  room.ellipses.push_back(person_in_laser_frame(c));
  room.range_noise_scale = 0.5;  // the datasheet's accuracy as a 2σ bound
  room.noise_seed = c.sim.seed;
  return room;
}

double pan_rad_per_pos(const ptu::Params& p) {
  return ptu::AxisScale::from_arcsec_per_pos(p.pan.resolution_arcsec_per_pos).rad_per_pos;
}

// A PTU-D46-17 in the configured step mode (sim.ptu_step_mode).
ptu::Params lab_ptu_params(const Config& c) {
  const ptu::StepMode mode = c.sim.ptu_full_step ? ptu::StepMode::kFull : ptu::StepMode::kHalf;
  ptu::Params p;
  p.pan = ptu::d46_17_axis(ptu::Axis::kPan, mode);
  p.tilt = ptu::d46_17_axis(ptu::Axis::kTilt, mode);
  p.power_up_homing = from_seconds(c.sim.homing_s);
  for (ptu::AxisParams* a : {&p.pan, &p.tilt}) {
    const double rad_per_pos =
        ptu::AxisScale::from_arcsec_per_pos(a->resolution_arcsec_per_pos).rad_per_pos;
    a->accel_pos_s2 = std::max(1, static_cast<std::int32_t>(std::lround(
                                      std::min(c.sim.ptu_accel_rad_s2 / rad_per_pos, 2e9))));
  }
  return p;
}

}  // namespace eyecontact::sim

namespace eyecontact {

LabRig::LabRig(const Config& c, Clock& clock)
    : scene_(std::make_unique<SharedScene>(sim::lab_room_scene(c))),
      // The virtual participant moves the person in this scene from the camera-capture stage.
      world_(std::make_unique<SimWorld>(c, *scene_, clock)) {}

LabRig::~LabRig() = default;

void LabRig::connect(const Config& c, const std::filesystem::path& folder,
                     DeviceDrivers::Line laser, DeviceDrivers::Line ptu) {
  drivers_ = std::make_unique<DeviceDrivers>(c, folder, std::move(laser), std::move(ptu));
}

Components LabRig::components() {
  Components k;
  drivers_->fill(k);
  k.head = world_.get();
  return k;
}

std::array<const DeviceHealth*, kWatchedDevices> LabRig::health() const {
  std::array<const DeviceHealth*, kWatchedDevices> h{};
  drivers_->fill(h);  // the simulated cameras have no health of their own
  return h;
}

void LabRig::attach(Channels& channels, RecordSink* records, Nanos origin) {
  world_->attach(channels.speech_heard, channels.eyes_shown, channels.gaze, records, origin);
}

void LabRig::stop() {
  if (drivers_) drivers_->close();
}

}  // namespace eyecontact
