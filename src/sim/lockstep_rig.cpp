#include "eyecontact/sim/lockstep_rig.hpp"

#include "eyecontact/devices/ptu/conversions.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"
#include "eyecontact/devices/serial/model_link.hpp"
#include "eyecontact/sim/lab.hpp"
#include "eyecontact/sim/sim_world.hpp"

namespace eyecontact {

namespace {
constexpr const char* kLaserName = "in-process URG-04LX model";
constexpr const char* kPtuName = "in-process PTU-D46 model";
}  // namespace

LockstepRig::LockstepRig(const Config& c, const std::filesystem::path& folder) {
  scene_ = std::make_unique<SharedScene>(sim::lab_room_scene(c));
  world_ = std::make_unique<SimWorld>(c, *scene_, clock_);
  scip::UrgModelConfig um;
  um.seed = c.sim.seed;
  um.boot_time = clock_.now();
  urg_model_ = std::make_unique<scip::UrgModel>(um, *scene_);
  ptu_model_ = std::make_unique<ptu::PtuModel>(sim::lab_ptu_params(c), ptu::Faults{}, clock_.now());
  // The participant sees the model's head move (run up to the frame's time first).
  const double rad_per_pos = ptu::AxisScale::from_arcsec_per_pos(
                                 ptu_model_->params().pan.resolution_arcsec_per_pos)
                                 .rad_per_pos;
  world_->watch_ptu([model = ptu_model_.get(), rad_per_pos](Nanos now) {
    model->advance(now);
    return PanReading{model->position_pos(ptu::Axis::kPan) * rad_per_pos,
                      model->velocity_pos_s(ptu::Axis::kPan) * rad_per_pos};
  });
  DeviceDrivers::Line laser{
      std::make_unique<serial::ModelLink<scip::UrgModel>>(*urg_model_, laser_clock_, kLaserName),
      kLaserName, &laser_clock_};
  DeviceDrivers::Line ptu{
      std::make_unique<serial::ModelLink<ptu::PtuModel>>(*ptu_model_, ptu_clock_, kPtuName),
      kPtuName, &ptu_clock_};
  drivers_ = std::make_unique<DeviceDrivers>(c, folder, std::move(laser), std::move(ptu));
}

LockstepRig::~LockstepRig() { stop(); }

RunMode LockstepRig::mode() {
  RunMode m;
  m.session_clock = &clock_;
  m.lockstep = true;
  m.record_waits_when_full = true;
  m.wall_time_in_record = false;
  m.realtime_requests = false;
  m.eyes = false;
  m.speech_in_real_time = false;
  m.simulated = true;
  return m;
}

Components LockstepRig::components() {
  Components k;
  drivers_->fill(k);
  k.head = world_.get();
  return k;
}

std::array<const DeviceHealth*, kWatchedDevices> LockstepRig::health() const {
  std::array<const DeviceHealth*, kWatchedDevices> h{};
  drivers_->fill(h);
  return h;
}

std::string LockstepRig::describe() const {
  return drivers_->describe() + ", virtual participant (head tracker, FDM) on";
}

void LockstepRig::attach(Channels& channels, RecordSink* records, Nanos origin) {
  world_->attach(channels.speech_heard, channels.eyes_shown, channels.gaze, records, origin);
}

void LockstepRig::stop() {
  if (drivers_) drivers_->close();
}

}  // namespace eyecontact
