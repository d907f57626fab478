#pragma once
// The daemon's devices: the URG-04LX and PTU-D46 drivers on the configured ports and, with --sim,
// their emulators on pseudo-terminals in the session folder (laser.pty, ptu.pty), so that the
// daemon talks real SCIP 2.0 and PTU-D46 bytes in simulation too. Also the body tracker (BTM)
// the particle-filter thread runs. Owns everything; the pipeline borrows raw pointers.
// On the robot also the FDM (vision.fdm.device): the forehead camera on its own thread, which
// publishes into the pipeline's gaze box once attach_gaze() is called.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/devices/fault_monitor.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/sim/fault_plan.hpp"
#include "eyecontact/vision/head_source.hpp"

namespace eyecontact {

namespace scip {
class RoomScene;
class UrgEmulator;
class UrgDriver;
class UrgModel;
}  // namespace scip
namespace ptu {
class PtuEmulator;
class PtuDriver;
class PtuModel;
}  // namespace ptu
class EllipseBodyTracker;
class FaultInjector;
class SharedScene;
class SimWorld;
namespace vision {
class ForeheadGazeSource;
}

class Devices {
 public:
  // sim: start the emulators first. Throws std::runtime_error when an emulator cannot be made,
  // or when a configured serial port is owned by another process (busy: the message names the
  // port and the owner's PID); the ports are taken here and kept for the drivers.
  // sim + lockstep (`--sim --fast`): no ptys and no emulator threads; the drivers talk to the
  // device models in-process (serial::ModelLink), each device on its own DeviceClock following
  // `clock` (the session's virtual clock).
  Devices(const Config& config, bool sim, const std::filesystem::path& session_folder,
          Clock& clock, bool lockstep = false);
  ~Devices();
  Devices(const Devices&) = delete;
  Devices& operator=(const Devices&) = delete;

  Components components() const;
  // The simulated world (with --sim), for attaching its channels; null on the robot.
  SimWorld* sim_world() const { return sim_world_.get(); }
  // One line for the operator log: what is wired to what.
  std::string describe() const;
  // The FDM (robot, vision.fdm.device not none): starts its thread, publishing GazeObservations
  // into `gaze` (Channels::gaze; it must outlive detach_gaze() or ~Devices). No-op without an FDM
  // (with --sim the simulated world publishes there instead) and on a second call.
  void attach_gaze(LatestBox<GazeObservation>& gaze);
  // Stops the FDM thread; idempotent. ~Devices calls it first.
  void detach_gaze();
  // The health of each configured device, by WatchedDevice (null = not configured; the
  // simulated cameras have none).
  std::array<const DeviceHealth*, kWatchedDevices> health() const;
  // Real-time simulation: starts carrying out `plan` on the emulators (runtime/fault_injector.hpp),
  // times relative to `origin`, with `sim_fault` records to `records`. Throws
  // std::invalid_argument without emulators (robot, or --fast).
  void inject_faults(std::vector<sim::PlannedFault> plan, Clock& clock, Nanos origin,
                     RecordSink* records);
  // Ends the plan (a running fault ends: the emulated device comes back); idempotent. Call it
  // before the record writer stops.
  void stop_faults();
  // Before the session starts (no stage thread runs yet): brings the PTU up for at most
  // `budget`, so that session_start can say what the unit reported and what the configured head
  // motions can reach on it. False without a PTU or when it is not up by then (its driver keeps
  // trying once the ptu-driver stage runs).
  bool bring_up_ptu(Nanos budget);
  // The PTU as its driver found it at the last bring-up, with the reach of HT, HS and AWAY;
  // null without a PTU or before it came up. Only while no stage thread runs.
  const ptu::PtuDriver* ptu_driver() const { return ptu_.get(); }
  // The vision models the robot's head tracker and FDM loaded (keys under vision.models, each
  // once); empty with --sim and without a person camera or FDM.
  const std::vector<std::string>& vision_models() const { return vision_models_; }
  // The FDM, null when there is none (for stats).
  const vision::ForeheadGazeSource* gaze_source() const { return gaze_.get(); }

 private:
  std::unique_ptr<DeviceClock> laser_clock_, ptu_clock_;  // lockstep only
  std::unique_ptr<SharedScene> scene_;
  std::unique_ptr<SimWorld> sim_world_;
  std::unique_ptr<HeadSource> head_;  // the robot's HDTM (vision.source)
  std::unique_ptr<vision::ForeheadGazeSource> gaze_;  // the robot's FDM (vision.fdm.device)
  std::string head_kind_;
  std::vector<std::string> vision_models_;
  const DeviceHealth* camera_health_ = nullptr;  // the person camera (vision.source camera)
  std::unique_ptr<FaultInjector> injector_;
  std::unique_ptr<scip::UrgEmulator> laser_emulator_;
  std::unique_ptr<ptu::PtuEmulator> ptu_emulator_;
  std::unique_ptr<scip::UrgModel> urg_model_;  // lockstep only
  std::unique_ptr<ptu::PtuModel> ptu_model_;
  std::unique_ptr<scip::UrgDriver> laser_;
  std::unique_ptr<ptu::PtuDriver> ptu_;
  std::unique_ptr<EllipseBodyTracker> tracker_;
  std::string laser_port_, ptu_port_;
};

}  // namespace eyecontact
