#include "eyecontact/sim/lockstep_rig.hpp"

#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"
#include "eyecontact/devices/serial/model_link.hpp"
#include "eyecontact/sim/sim_world.hpp"

namespace eyecontact {

namespace {
constexpr const char* kLaserName = "in-process URG-04LX model";
constexpr const char* kPtuName = "in-process PTU-D46 model";
}  // namespace

LockstepRig::LockstepRig(const Config& c, const std::filesystem::path& folder)
    : LabRig(c, clock) {
  scip::UrgModelConfig um;
  um.seed = c.sim.seed;
  um.boot_time = clock.now();
  urg_model_ = std::make_unique<scip::UrgModel>(um, *scene_);
  ptu_model_ = std::make_unique<ptu::PtuModel>(sim::lab_ptu_params(c), ptu::Faults{}, clock.now());
  // The participant sees the model's head move (run up to the frame's time first).
  const double rad_per_pos = sim::pan_rad_per_pos(ptu_model_->params());
  world_->watch_ptu([model = ptu_model_.get(), rad_per_pos](Nanos now) {
    model->advance(now);
    return PanReading{model->position_pos(ptu::Axis::kPan) * rad_per_pos,
                      model->velocity_pos_s(ptu::Axis::kPan) * rad_per_pos};
  });
  connect(c, folder,
          {std::make_unique<serial::ModelLink<scip::UrgModel>>(*urg_model_, laser_clock, kLaserName),
           kLaserName, &laser_clock},
          {std::make_unique<serial::ModelLink<ptu::PtuModel>>(*ptu_model_, ptu_clock, kPtuName),
           kPtuName, &ptu_clock});
}

LockstepRig::~LockstepRig() { stop(); }

RunMode LockstepRig::mode() {
  RunMode m;
  m.session_clock = &clock;
  m.lockstep = true;
  m.record_waits_when_full = true;
  m.record_batches = true;
  m.wall_time_in_record = false;
  m.realtime_requests = false;
  m.eyes = false;
  m.speech_in_real_time = false;
  m.simulated = true;
  return m;
}

std::string LockstepRig::describe() const {
  return drivers_->describe() + ", virtual participant (head tracker, FDM) on";
}

}  // namespace eyecontact
