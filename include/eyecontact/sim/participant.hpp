#pragma once
// VirtualParticipant: the seated person of the paper's experiment (docs/simulation.md).
// Deterministic: step() takes what the robot does this step and the step length,
// and returns the participant's true state; no threads, no clock reads (time is the sum of the
// dt_s given), no heap after construction; the same seed gives the same sequence.
//
// Behaviour:
//  - Viewing: looks at a painting of the scripted group (SimRoom::painting_group of
//    sim.situation) for a dwell time N(dwell_mean, dwell_sd) ≥ dwell_min counted from arrival,
//    then turns to another painting of the group (head at head_speed, body at body_speed; the
//    body turns only for what lies beyond head_turn_max).
//  - At the onset of each robot action (HT, HS, RT, BLINK: the step its flag goes true), decides
//    once whether to respond, with p = sim.response[action][field of view] where the field of
//    view is where MR is in the person's visual field at that moment (SimRoom::field_of_view).
//    Each action's draw is independent: the table is "given that the earlier actions failed".
//    Onsets while already responding or gazing are not drawn (a BLINK while gazing is the
//    robot's awareness display: it lengthens the gaze, below).
//  - Responding: after a latency N(latency_mean, latency_sd) clipped to [min, max] (counted from
//    the onset) turns head (and body) toward MR; on arrival looks at it (looking_at_robot) for a
//    gaze time N(gaze_mean, gaze_sd) — or, once the robot blinks during the gaze, a total gaze
//    time N(gaze_blink_mean, gaze_blink_sd) from the gaze start (paper Table 3) — then returns
//    to a painting of the group.
// Angles in radians (room frame), lengths in metres, times in seconds.

#include <array>
#include <cstdint>

#include "eyecontact/behaviour/method_table.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/sim/random.hpp"
#include "eyecontact/sim/room.hpp"

namespace eyecontact::sim {

// What the robot does this step, as the participant could perceive it.
struct ParticipantInput {
  // Whether each attention action is in progress this step, indexed by Action (HT, HS, RT,
  // BLINK): HT while the head turns toward the person, HS while it shakes, RT while it speaks,
  // BLINK while the eyes blink. AWAY is not a stimulus.
  std::array<bool, 4> acting{};
  double robot_head_yaw_rad = 0.0;      // MR's facing, room frame (SimRoom::robot_head_yaw_rad)
  bool robot_faces_participant = false;  // SimRoom::robot_faces (kept in the truth record)

  void set(Action a, bool on) {
    if (a != Action::AWAY) acting[static_cast<std::size_t>(a)] = on;
  }
  bool active(Action a) const {
    return a != Action::AWAY && acting[static_cast<std::size_t>(a)];
  }
};

enum class GazeTarget : std::uint8_t { kPainting, kRobot };
enum class ParticipantPhase : std::uint8_t {
  kViewing,     // at or turning to a painting of the group
  kLatency,     // decided to respond; still on the painting
  kTurning,     // turning toward MR
  kGazing,      // looking at MR
};
std::string_view to_string(ParticipantPhase p);

// The participant's true state after a step (the `truth` record's content).
struct ParticipantState {
  double t_s = 0.0;                 // participant time: the sum of the dt_s so far
  Pose2 body;                       // x_m, y_m on the seat; yaw_rad = body orientation θ
  double head_x_m = 0.0, head_y_m = 0.0, head_z_m = 0.0;  // eyes, room frame
  double head_yaw_rad = 0.0, head_pitch_rad = 0.0;        // room frame
  GazeTarget target = GazeTarget::kPainting;
  int painting = 0;                 // 1..7: the painting looked at (or last looked at)
  bool on_target = false;           // the head has arrived at the target
  bool looking_at_robot = false;    // gazes at MR (the participant's side of gaze crossing)
  ParticipantPhase phase = ParticipantPhase::kViewing;
  Situation field_of_view = Situation::UNKNOWN;  // where MR is in the visual field
  double alpha_rad = 0.0, beta_rad = 0.0, theta_rad = 0.0;  // relative to MR (SRM angles)
  bool robot_faces_participant = false;  // from the input
  // The latest response decision: which action's onset, and the outcome of its draw.
  bool decided = false;             // an onset was drawn this step
  Action last_action = Action::HT;
  bool last_will_respond = false;
  std::uint32_t onsets = 0;         // onsets drawn so far
  std::uint32_t responses = 0;      // … of which answered
  bool blinked_during_gaze = false;
  double turn_start_s = -1.0;       // the latest response's turn toward MR began (−1: none)
  double gaze_start_s = -1.0;       // of the current or last gaze (−1: none yet)
  double gaze_end_s = -1.0;         // of the last finished gaze

  Eigen::Vector3d head_position() const { return {head_x_m, head_y_m, head_z_m}; }
};

struct ParticipantParams {
  SimParticipantConfig behaviour;
  SimResponseConfig response;
  Situation situation = SimConfig{}.situation;  // the scripted painting group (sim.situation)
  std::uint64_t seed = SimConfig{}.seed;

  static ParticipantParams from_config(const Config& c);
  double probability(Action a, Situation fov) const;
};

class VirtualParticipant {
 public:
  // Throws std::invalid_argument when the room has no painting for the scripted situation.
  VirtualParticipant(const SimRoom& room, const ParticipantParams& params);

  const ParticipantState& step(const ParticipantInput& in, double dt_s);
  const ParticipantState& state() const { return state_; }
  const SimRoom& room() const { return room_; }
  const ParticipantParams& params() const { return params_; }

 private:
  void look_at_painting(std::size_t index);
  void choose_next_painting();
  void on_onset(Action a);
  void move(double dt_s);
  void update_derived();
  double draw_dwell();
  double draw_latency();
  double draw_gaze(bool blink);

  const SimRoom& room_;
  ParticipantParams params_;
  Random rng_;
  std::span<const std::size_t> group_;
  ParticipantState state_;
  std::array<bool, 4> was_acting_{};
  std::size_t painting_index_ = 0;
  // Seat-relative angles (the participant turns through their front, never the back).
  double head_rel_rad_ = 0.0, body_rel_rad_ = 0.0, pitch_rad_ = 0.0;
  double target_head_rel_rad_ = 0.0, target_body_rel_rad_ = 0.0, target_pitch_rad_ = 0.0;
  double dwell_end_s_ = -1.0;    // −1 until the painting is reached
  double respond_at_s_ = 0.0;
  double gaze_until_s_ = 0.0;
};

// The `truth` record (docs/daemon.md, sim only): head and body pose, what the participant
// looks at, and where MR is in their visual field. Degrees at this edge.
Record make_truth_record(double t_s, const ParticipantState& s);

}  // namespace eyecontact::sim
