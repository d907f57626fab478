#pragma once
// The virtual world's sensors, from the participant's true state (sim/participant.hpp) to what
// the devices would report. Deterministic (seeded), no threads, no clock reads, no heap.
//
//  - HeadSensor: the person-facing head tracker (HDTM, paper §4.2 and Table 1: within 3°, over
//    ±90° of yaw). Errors are a first-order Gauss–Markov process per angle and per coordinate
//    (σ = noise, correlation time noise_correlation_s; 0 = white), because a tracker's error
//    drifts slowly rather than jumping every frame. The head is lost (visible = false) when its
//    yaw relative to the line of sight to the camera exceeds lost_beyond, or when it leaves the
//    camera's field of view.
//  - FdmModel: the forehead camera "sees a frontal face" when the participant looks at MR and
//    the face is inside the forehead camera's view and frontal to it within the FDM thresholds
//    (vision.fdm.hfov_deg, max_yaw_deg, max_pitch_deg). One raw frame verdict; the FDM's
//    debouncer (vision::FrontalDebouncer) stays the daemon's.
//  - participant_ellipse / scene_people: the participant's shoulders for the URG emulator's
//    RoomScene, in the laser's frame.

#include <cstddef>
#include <span>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/sim/participant.hpp"
#include "eyecontact/sim/random.hpp"
#include "eyecontact/sim/room.hpp"

namespace eyecontact::sim {

struct HeadSensorParams {
  // Defaults are the config's (sim.head_tracker.*, sim.seed).
  double noise_rad = SimHeadTrackerConfig{}.noise_rad;
  double noise_correlation_s = SimHeadTrackerConfig{}.noise_correlation_s;
  double position_noise_m = SimHeadTrackerConfig{}.position_noise_m;
  std::uint64_t seed = SimConfig{}.seed;  // the session seed; the sensor uses its own stream

  static HeadSensorParams from_config(const Config& c);
  bool operator==(const HeadSensorParams&) const = default;
};

class HeadSensor {
 public:
  // Visibility comes from the room (camera pose, field of view, lost_beyond).
  HeadSensor(const SimRoom& room, const HeadSensorParams& params);
  // One tracker frame for the participant's true state; dt_s = time since the previous frame
  // (drives the error process). The error process advances whether or not the head is seen.
  HeadObservation observe(const ParticipantState& truth, Nanos stamp, double dt_s);

 private:
  double advance(double& error, double sigma, double rho);

  const SimRoom& room_;
  HeadSensorParams params_;
  Random rng_;
  bool started_ = false;
  std::array<double, 3> angle_error_{};     // yaw, pitch, roll
  std::array<double, 3> position_error_{};  // x, y, z
};

struct FdmModelParams {
  // Defaults are the config's (vision.fdm.*, frames.forehead_camera).
  double hfov_rad = FdmConfig{}.hfov_rad;
  double max_yaw_rad = FdmConfig{}.max_yaw_rad;
  double max_pitch_rad = FdmConfig{}.max_pitch_rad;
  Pose2 forehead_camera = FramesConfig{}.forehead_camera;  // relative to MR's pan frame

  static FdmModelParams from_config(const Config& c);
  bool operator==(const FdmModelParams&) const = default;
};

class FdmModel {
 public:
  FdmModel(const SimRoom& room, const FdmModelParams& params) : room_(room), params_(params) {}
  // The raw frontal-face verdict of one forehead-camera frame; pan_rad is MR's pan relative to
  // pan zero (what the PTU reports).
  bool frontal_face(const ParticipantState& truth, double pan_rad) const;
  // The forehead camera's pose in the room for a pan angle.
  Pose2 forehead_camera_pose(double pan_rad) const;

 private:
  const SimRoom& room_;
  FdmModelParams params_;
};

struct LaserSceneParams {
  Pose2 laser = FramesConfig{}.laser;                               // frames.laser
  double shoulder_semi_axis_m = BodyConfig{}.shoulder_semi_axis_m;  // body.* (the tracker's model)
  double depth_semi_axis_m = BodyConfig{}.depth_semi_axis_m;

  static LaserSceneParams from_config(const Config& c);
  bool operator==(const LaserSceneParams&) const = default;
};

// The participant's body ellipse in the laser frame: centre, a axis across the shoulders
// (θ + 90°), semi-axes from the config.
scip::SceneEllipse participant_ellipse(const ParticipantState& truth, const LaserSceneParams& p);
// The people of the laser scene into `out`; returns how many were written (one participant
// today; 0 if `out` is empty). Pass `out.first(n)` to RoomScene::set_ellipses.
std::size_t scene_people(const ParticipantState& truth, const LaserSceneParams& p,
                         std::span<scip::SceneEllipse> out);

}  // namespace eyecontact::sim
