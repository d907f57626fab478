#pragma once
// SimRoom: the geometry of the paper's experiment room (§6.2, figure 7), all poses from the
// config. A participant sits on a seat (sim.person: position and the direction they face) in
// front of seven paintings P1–P7 hung on an arc around them (sim.paintings, bearings relative to
// the seat's facing, about 180° in all); the moving robot head (MR, frames.robot_head, driven by
// the daemon) and the static one (SR, sim.static_head) stand in the participant's right and left
// monocular fields; the person-facing camera (frames.camera) tracks the head.
//
// Conventions (core/geometry.hpp, the SRM's in behaviour/srm.hpp): room frame, radians.
//   α = yaw of the head direction relative to the direction from the head to MR, in (-π, π];
//   β = head pitch minus the elevation of MR seen from the head;
//   θ = body orientation relative to the direction from the body centre to MR.
// field_of_view() says where MR is in the participant's visual field (α alone: CFOV |α| ≤ 10°,
// NPFOV ≤ 70°, FPFOV ≤ 90°, else OFOV — the SRM's thresholds); srm_situation() is what the SRM's
// rules give on the true poses (head visibility to the camera and body θ included), i.e. what a
// perfect tracker would make the SRM recognise. Painting groups (the `--situation` scripts) are
// the paintings whose srm_situation() is that situation.
//
// Pure and immutable after construction: every helper is const, nothing allocates.

#include <array>
#include <cstddef>
#include <span>

#include "eyecontact/behaviour/srm.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact::sim {

struct Direction {
  double yaw_rad = 0.0;    // room frame, CCW from x
  double pitch_rad = 0.0;  // positive up
};

// How a seated person holds body and head to look at something.
struct Posture {
  double body_yaw_rad = 0.0;   // room frame (θ of the BTM)
  double head_yaw_rad = 0.0;   // room frame
  double head_pitch_rad = 0.0;
};

struct Painting {
  int number = 0;                // 1..7 (P1..P7)
  double bearing_rad = 0.0;      // from the seat, relative to the seat's facing (left > 0)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // centre, room frame
  Posture posture;               // how the participant looks at it
  Situation situation = Situation::UNKNOWN;  // srm_situation() while looking at it
  Situation field_of_view = Situation::UNKNOWN;  // where MR is meanwhile
};

struct SimRoomParams {
  // Defaults are the config's (core/config.hpp); from_config() is the one mapping.
  Pose2 seat = SimConfig{}.person;                                    // sim.person
  double eye_height_m = SimParticipantConfig{}.eye_height_m;          // sim.participant.*
  double head_turn_max_rad = SimParticipantConfig{}.head_turn_max_rad;  // head vs body
  Pose2 robot_head = FramesConfig{}.robot_head;  // frames.robot_head: MR pan axis, yaw = pan 0
  double robot_head_height_m = FramesConfig{}.robot_head_height_m;
  Pose2 static_head = SimConfig{}.static_head;   // sim.static_head (same height as MR)
  Pose2 camera = FramesConfig{}.camera;          // frames.camera: person-facing camera
  double camera_height_m = FramesConfig{}.camera_height_m;
  double camera_hfov_rad = VisionCameraConfig{}.hfov_rad;            // vision.camera.hfov_deg
  double lost_beyond_rad = SimHeadTrackerConfig{}.lost_beyond_rad;   // sim.head_tracker.*
  double painting_distance_m = SimPaintingsConfig{}.distance_m;      // sim.paintings.*
  double painting_height_m = SimPaintingsConfig{}.height_m;
  std::array<double, SimPaintingsConfig::kCount> painting_bearing_rad =
      SimPaintingsConfig{}.bearing_rad;
  SrmParams srm;  // the daemon's SRM thresholds (srm.*); robot_head is taken from above

  static SimRoomParams from_config(const Config& c);
  bool operator==(const SimRoomParams&) const = default;
};

class SimRoom {
 public:
  static constexpr std::size_t kPaintings = SimPaintingsConfig::kCount;

  explicit SimRoom(const SimRoomParams& params);

  const SimRoomParams& params() const { return params_; }
  const std::array<Painting, kPaintings>& paintings() const { return paintings_; }
  const Painting& painting(std::size_t index) const { return paintings_[index]; }  // 0-based
  // Indices (0-based, ascending) of the paintings whose srm_situation() is `s`; empty for
  // UNKNOWN or a layout that gives none.
  std::span<const std::size_t> painting_group(Situation s) const;

  // The participant's head (eyes) for a body on the seat: above the body centre.
  Eigen::Vector3d head_position(const Pose2& body) const;
  Eigen::Vector3d seated_head_position() const;
  Eigen::Vector3d robot_head_position() const;
  Eigen::Vector3d static_head_position() const;
  Eigen::Vector3d camera_position() const;

  static Direction direction(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  Direction direction_to_painting(const Eigen::Vector3d& head, std::size_t index) const;
  Direction direction_to_robot(const Eigen::Vector3d& head) const;
  Direction direction_to_static_head(const Eigen::Vector3d& head) const;

  // Posture to look at `target` from the seat: the head turns up to head_turn_max relative to
  // the seat's facing, the body turns the rest (a painting behind needs the body).
  Posture posture_toward(const Eigen::Vector3d& target) const;
  // Angles relative to the seat's facing (left > 0), the frame the participant turns in.
  double seat_relative(double room_yaw_rad) const;

  double alpha_rad(const Eigen::Vector3d& head, double head_yaw_rad) const;
  double beta_rad(const Eigen::Vector3d& head, double head_pitch_rad) const;
  double theta_rad(const Pose2& body) const;
  // Where MR is in the participant's visual field, from α (never UNKNOWN).
  Situation field_of_view(const Eigen::Vector3d& head, double head_yaw_rad) const;
  // The head's yaw relative to the line of sight to the person-facing camera (0: facing it).
  double yaw_to_camera_rad(const Eigen::Vector3d& head, double head_yaw_rad) const;
  // The camera sees the head: the head inside the camera's horizontal field of view and
  // |yaw_to_camera| ≤ lost_beyond (paper Table 1: ±90°).
  bool head_visible_to_camera(const Eigen::Vector3d& head, double head_yaw_rad) const;
  // The SRM's rules (classify_situation) on true poses.
  Situation srm_situation(const Pose2& body, double head_yaw_rad, double head_pitch_rad) const;

  // MR's facing in the room for a pan angle (relative to pan zero, as the PTU reports it).
  double robot_head_yaw_rad(double pan_rad) const;
  // MR faces the head: |MR facing − direction from MR to the head| ≤ tolerance.
  bool robot_faces(const Eigen::Vector3d& head, double robot_head_yaw_rad,
                   double tolerance_rad) const;

 private:
  SimRoomParams params_;
  std::array<Painting, kPaintings> paintings_{};
  // Per situation (CFOV..OFOV): indices and count.
  std::array<std::array<std::size_t, kPaintings>, 4> groups_{};
  std::array<std::size_t, 4> group_sizes_{};
};

}  // namespace eyecontact::sim
