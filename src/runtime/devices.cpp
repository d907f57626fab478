#include "eyecontact/runtime/devices.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/ptu/emulator.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "eyecontact/devices/serial/model_link.hpp"
#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"
#include "eyecontact/runtime/fault_injector.hpp"
#include "eyecontact/runtime/sim_world.hpp"
#include "eyecontact/vision/camera_sources.hpp"
#include "eyecontact/vision/forehead_gaze_source.hpp"
#include "eyecontact/vision/udp_head_source.hpp"
#include "eyecontact/tracking/ellipse_body_tracker.hpp"

namespace eyecontact {

namespace {

// The link to a configured port. A serial port is opened here, at start-up, and stays open for
// the driver (with its lock: one owner per port): a port that another process owns (a second
// eyecontactd, an `eyecontact probe`) throws, so the daemon refuses to start instead of
// fighting over the device. A port that is absent or fails otherwise is the driver's to report
// and retry. A tcp:HOST:PORT sensor is not a file: nothing to lock, connected by the driver.
std::unique_ptr<serial::Link> make_link(const std::string& port, int baud, const char* device) {
  if (port.rfind("tcp:", 0) == 0) {
    const auto colon = port.rfind(':');
    return serial::make_tcp_link(port.substr(4, colon - 4),
                                 static_cast<unsigned short>(std::stoi(port.substr(colon + 1))));
  }
  auto link = serial::make_serial_link(port, static_cast<unsigned>(baud));
  if (!link->open() && link->busy())
    throw std::runtime_error(fmt::format("{} port {}", device, link->error()));
  return link;
}

// The simulated person in the laser's own frame, as the emulator's scene wants it.
scip::SceneEllipse person_in_laser_frame(const Config& c) {
  const Eigen::Vector2d p =
      c.frames.laser.isometry().inverse() * c.sim.person.position();
  scip::SceneEllipse e;
  e.x_m = p.x();
  e.y_m = p.y();
  // The ellipse's a axis runs across the shoulders: 90° from the direction the body faces.
  e.theta_rad = wrap_angle(c.sim.person.yaw_rad - c.frames.laser.yaw_rad + kPi / 2);
  e.a_m = c.body.shoulder_semi_axis_m;
  e.b_m = c.body.depth_semi_axis_m;
  return e;
}

// The URG emulator's room with the seated person (the virtual participant moves them).
scip::RoomSceneConfig sim_room_scene(const Config& c) {
  scip::RoomSceneConfig room;
  room.width_m = c.sim.room_width_m;
  room.depth_m = c.sim.room_depth_m;
  room.ellipses.push_back(person_in_laser_frame(c));
  room.range_noise_scale = 0.5;  // the datasheet's accuracy as a 2σ bound
  room.noise_seed = c.sim.seed;
  return room;
}

// The simulated lab's PTU: a PTU-D46-17 in the configured step mode (sim.ptu_step_mode).
ptu::Params sim_ptu_params(const Config& c) {
  const ptu::StepMode mode = c.sim.ptu_full_step ? ptu::StepMode::kFull : ptu::StepMode::kHalf;
  ptu::Params p;
  p.pan = ptu::d46_17_axis(ptu::Axis::kPan, mode);
  p.tilt = ptu::d46_17_axis(ptu::Axis::kTilt, mode);
  p.power_up_homing = from_seconds(c.sim.homing_s);
  for (ptu::AxisParams* a : {&p.pan, &p.tilt}) {
    const double rad_per_pos = ptu::AxisScale::from_arcsec_per_pos(a->resolution_arcsec_per_pos).rad_per_pos;
    a->accel_pos_s2 = std::max(1, static_cast<std::int32_t>(std::lround(
                                      std::min(c.sim.ptu_accel_rad_s2 / rad_per_pos, 2e9))));
  }
  return p;
}

// The head motions of the method (behaviour.*, paper §4.3) whose reach the PTU driver checks.
std::vector<ptu::MotionCheck> motion_checks(const Config& c) {
  return {{"HT", c.behaviour.ht_speed_rad_s, 0.0},
          {"HS", c.behaviour.hs_speed_rad_s, 2.0 * c.behaviour.hs_amplitude_rad},
          {"AWAY", c.behaviour.away_speed_rad_s, 0.0}};
}

}  // namespace

Devices::Devices(const Config& c, bool sim, const std::filesystem::path& folder, Clock& clock,
                 bool lockstep)
    : laser_port_(c.devices.laser.port), ptu_port_(c.devices.ptu.port) {
  lockstep = lockstep && sim;
  std::unique_ptr<serial::Link> laser_link, ptu_link;
  if (lockstep) {
    // Fast simulation: the same drivers and device models, joined in-process (ModelLink) on
    // device clocks that follow the session's virtual clock.
    laser_clock_ = std::make_unique<DeviceClock>(clock);
    ptu_clock_ = std::make_unique<DeviceClock>(clock);
    scene_ = std::make_unique<SharedScene>(sim_room_scene(c));
    sim_world_ = std::make_unique<SimWorld>(c, *scene_, clock);
    scip::UrgModelConfig um;
    um.seed = c.sim.seed;
    um.boot_time = clock.now();
    urg_model_ = std::make_unique<scip::UrgModel>(um, *scene_);
    ptu_model_ = std::make_unique<ptu::PtuModel>(sim_ptu_params(c), ptu::Faults{}, clock.now());
    laser_port_ = "in-process URG-04LX model";
    ptu_port_ = "in-process PTU-D46 model";
    laser_link = std::make_unique<serial::ModelLink<scip::UrgModel>>(*urg_model_, *laser_clock_,
                                                                     laser_port_);
    ptu_link = std::make_unique<serial::ModelLink<ptu::PtuModel>>(*ptu_model_, *ptu_clock_,
                                                                  ptu_port_);
  } else if (sim) {
    laser_port_ = (folder / "laser.pty").string();
    ptu_port_ = (folder / "ptu.pty").string();
    scene_ = std::make_unique<SharedScene>(sim_room_scene(c));
    // The virtual participant moves the person in this scene from the camera-capture thread.
    sim_world_ = std::make_unique<SimWorld>(c, *scene_, clock);
    scip::UrgEmulatorConfig ue;
    ue.link_path = laser_port_;
    ue.model.seed = c.sim.seed;
    laser_emulator_ = std::make_unique<scip::UrgEmulator>(ue, *scene_, clock);
    laser_emulator_->start();
    ptu::PtuEmulatorOptions pe;
    pe.link_path = ptu_port_;
    pe.params = sim_ptu_params(c);
    ptu_emulator_ = std::make_unique<ptu::PtuEmulator>(pe, clock);
  }
  // Both ports are taken before either driver exists, so a busy one refuses the start before a
  // driver has said anything to its device.
  if (laser_port_ != "none" && !laser_link)
    laser_link = make_link(laser_port_, c.devices.laser.baud, "laser");
  if (ptu_port_ != "none" && !ptu_link) ptu_link = make_link(ptu_port_, c.devices.ptu.baud, "PTU");
  if (laser_port_ != "none") {
    scip::UrgDriverConfig dc;
    if (c.devices.capture) dc.capture_path = (folder / "laser.scip").string();
    laser_ = std::make_unique<scip::UrgDriver>(std::move(laser_link),
                                               laser_clock_ ? *laser_clock_ : clock, dc);
  }
  if (ptu_port_ != "none") {
    ptu::PtuDriverOptions po;
    if (c.devices.capture) po.capture_path = (folder / "ptu.log").string();
    po.accel_rad_s2 = c.devices.ptu.accel_rad_s2;
    po.base_speed_rad_s = c.devices.ptu.base_speed_rad_s;
    po.motion_checks = motion_checks(c);
    ptu_ = std::make_unique<ptu::PtuDriver>(std::move(ptu_link), ptu_clock_ ? *ptu_clock_ : clock,
                                            po);
  }
  tracker_ = std::make_unique<EllipseBodyTracker>(BodyTrackerParams::from_config(c));
  // HDTM on the robot: the camera pipeline or head poses from another tracker over UDP
  // (vision.source). A missing model or an unbindable port throws: the daemon refuses to start.
  // The vision models are loaded here and only here, each only if the config uses it
  // (vision::models_in_use); --sim's virtual heads and FDM need none.
  if (!sim) {
    switch (c.vision.source) {
      case HeadInput::kCamera: {
        if (!camera_head_configured(c)) break;  // vision.camera.device: none
        auto camera = std::make_unique<vision::CameraHeadSource>(c, clock);
        camera_health_ = &camera->health();
        vision_models_ = camera->models();
        head_ = std::move(camera);
        head_kind_ = "camera " + c.vision.camera.device;
        break;
      }
      case HeadInput::kUdp:
        head_ = std::make_unique<vision::UdpHeadSource>(c, clock);
        head_kind_ = fmt::format("UDP {}:{}", c.vision.udp.bind, c.vision.udp.port);
        break;
      case HeadInput::kNone:
        break;
    }
    // FDM: the forehead camera on its own thread (started by attach_gaze). A missing model, a
    // camera that cannot be opened or the person camera's device throws: refuse to start.
    if (fdm_configured(c)) {
      gaze_ = std::make_unique<vision::ForeheadGazeSource>(c, clock);
      for (const std::string& m : gaze_->models())
        if (std::find(vision_models_.begin(), vision_models_.end(), m) == vision_models_.end())
          vision_models_.push_back(m);
    }
  }
}

bool Devices::bring_up_ptu(Nanos budget) { return ptu_ && ptu_->bring_up(budget); }

void Devices::attach_gaze(LatestBox<GazeObservation>& gaze) {
  if (gaze_) gaze_->start(gaze);
}

void Devices::detach_gaze() {
  if (gaze_) gaze_->stop();
}

void Devices::inject_faults(std::vector<sim::PlannedFault> plan, Clock& clock, Nanos origin,
                            RecordSink* records) {
  if (plan.empty()) return;
  if (!laser_emulator_ && !ptu_emulator_)
    throw std::invalid_argument("planned faults need the emulated devices of --sim (not --fast)");
  injector_ = std::make_unique<FaultInjector>(std::move(plan), laser_emulator_.get(),
                                              ptu_emulator_.get(), clock, origin, records);
  injector_->start();
}

void Devices::stop_faults() {
  if (injector_) injector_->stop();
}

Devices::~Devices() {
  detach_gaze();  // before anything it might publish to goes away
  injector_.reset();  // the emulators come back healthy before the drivers close
  // Drivers first (QT to the laser, link closed), then the emulators they talk to.
  laser_.reset();
  ptu_.reset();
  laser_emulator_.reset();
  ptu_emulator_.reset();
  urg_model_.reset();
  ptu_model_.reset();
}

std::array<const DeviceHealth*, kWatchedDevices> Devices::health() const {
  std::array<const DeviceHealth*, kWatchedDevices> h{};
  if (laser_) h[static_cast<std::size_t>(WatchedDevice::kLaser)] = &laser_->health();
  if (ptu_) h[static_cast<std::size_t>(WatchedDevice::kPtu)] = &ptu_->health();
  h[static_cast<std::size_t>(WatchedDevice::kCamera)] = camera_health_;
  if (gaze_) h[static_cast<std::size_t>(WatchedDevice::kFdm)] = &gaze_->health();
  return h;
}

Components Devices::components() const {
  Components k;
  k.laser = laser_.get();
  k.body_tracker = tracker_.get();
  k.ptu = ptu_.get();
  k.head = sim_world_ ? static_cast<HeadSource*>(sim_world_.get()) : head_.get();
  return k;
}

std::string Devices::describe() const {
  return fmt::format("laser {}{}, PTU {}{}, body tracker on{}{}", laser_ ? laser_port_ : "none",
                     laser_emulator_ ? " (emulated URG-04LX)" : "", ptu_ ? ptu_port_ : "none",
                     ptu_emulator_ ? " (emulated PTU-D46)" : "",
                     sim_world_ ? ", virtual participant (head tracker, FDM) on"
                     : head_    ? ", head pose from " + head_kind_
                                : std::string(", no head input"),
                     sim_world_ ? std::string()
                     : gaze_    ? ", FDM on forehead camera " + gaze_->device()
                                : std::string(", no FDM"));
}

}  // namespace eyecontact
