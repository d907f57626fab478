#pragma once
// SRM: the paper's situation recognition rules (paper §4.2 "Situation Recognition Module", with
// its typos resolved into one consistent reading). Deterministic: plain inputs, plain outputs,
// no clock reads, no threads, no I/O, no heap after construction.
//
// Angles (core/geometry.hpp conventions, all in the room frame, radians):
//   α = yaw of the person's head direction relative to the direction from the person's head to
//       the robot head, wrapped to (-π, π]. α > 0: the person looks counter-clockwise (to their
//       left) of the robot. Person at (0,0) looking +x, robot head at (0,1): α = −90°.
//   β = pitch of the head direction minus the elevation of the direction to the robot head.
//   θ = the target body's orientation relative to the direction from the body centre to the
//       robot head (ground plane), wrapped to (-π, π].
// An angle that cannot be computed (no fresh head, no fresh body) is NaN; records write null.

#include <cstdint>

#include "eyecontact/behaviour/situation_recognizer.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/record_sink.hpp"

namespace eyecontact {

// The SRM's parameters: defaults from the config (srm.*, frames.robot_head*), one mapping.
struct SrmParams {
  // Thresholds (paper §4.2; config in degrees, converted once by the config reader).
  double cfov_alpha_max_rad = SrmConfig{}.cfov_alpha_max_rad;    // CFOV:  |α| ≤ 10°
  double npfov_alpha_max_rad = SrmConfig{}.npfov_alpha_max_rad;  // NPFOV: 10° < |α| ≤ 70°
  double fpfov_alpha_max_rad = SrmConfig{}.fpfov_alpha_max_rad;  // FPFOV: 70° < |α| ≤ 90°
  double beta_max_rad = SrmConfig{}.beta_max_rad;  // |β| ≤ 10° for CFOV, NPFOV, FPFOV
  double ofov_theta_min_rad = SrmConfig{}.ofov_theta_min_rad;    // OFOV:  90° < |θ| ≤ 180°
  // Paper §4.2: "remains 30 frames in the same direction" (1 s at 30 Hz).
  int debounce_frames = SrmConfig{}.debounce_frames;
  // The moving robot head's pan axis (frames.robot_head); its base never moves, so it is a
  // parameter, not an input.
  Pose2 robot_head = FramesConfig{}.robot_head;
  double robot_head_height_m = FramesConfig{}.robot_head_height_m;
  // Observations older than this count as absent (head: not visible; body: no person).
  double head_timeout_s = SrmConfig{}.head_timeout_s;
  double body_timeout_s = SrmConfig{}.body_timeout_s;

  static SrmParams from_config(const Config& c);
  bool operator==(const SrmParams&) const = default;
};

// What one frame's rules look at.
struct SituationInputs {
  bool person = false;        // a fresh target body or a fresh visible head
  bool head_visible = false;  // a fresh head observation that says visible
  bool body_present = false;  // a fresh target body
  double alpha_rad = 0.0;     // valid when head_visible
  double beta_rad = 0.0;      // valid when head_visible
  double theta_rad = 0.0;     // valid when body_present
};

// The raw (undebounced) rule table. Precedence, and why:
//  1. no person → UNKNOWN (no person tracked).
//  2. a visible head with |β| ≤ 10° and |α| ≤ 90° → CFOV / NPFOV / FPFOV: the head direction is
//     the better gaze cue; the body is the fallback "when the system loses the head" (§4.2).
//  3. head not visible, or 90° < |θ| ≤ 180° → OFOV.
//  4. anything else (|β| > 10°, |α| > 90° with a forward-facing body) → UNKNOWN.
Situation classify_situation(const SituationInputs& in, const SrmParams& p);

class Srm final : public SituationRecognizer {
 public:
  explicit Srm(SrmParams params = {});

  void on_bodies(const BodySet& bodies) override;
  void on_head(const HeadObservation& head) override;
  // One call = one frame of the debouncer.
  SituationEstimate estimate(Nanos now) override;

  // True when the last estimate() changed the recognised situation.
  bool recognised_changed() const { return changed_; }
  // The body the angles θ refer to (id of BodyEstimate), when one is present.
  bool has_target() const { return has_target_; }
  std::uint32_t target_id() const { return target_id_; }
  const BodyEstimate& target_body() const { return target_; }
  const SrmParams& params() const { return params_; }

 private:
  void select_target();

  SrmParams params_;
  BodySet bodies_{};
  HeadObservation head_{};
  bool have_bodies_ = false;
  bool have_head_ = false;
  bool has_target_ = false;
  std::uint32_t target_id_ = 0;
  BodyEstimate target_{};
  Situation recognised_ = Situation::UNKNOWN;
  Situation candidate_ = Situation::UNKNOWN;
  int candidate_frames_ = 0;
  bool changed_ = false;
};

// Writes the `situation` record (docs/daemon.md: situation, alpha_deg, beta_deg, theta_deg)
// when the recognised situation differs from the last one written. Works with any recognizer.
// Starts from UNKNOWN: the first record appears when a situation is first recognised.
class SituationRecorder {
 public:
  // Returns true when a record was submitted.
  bool observe(const SituationEstimate& estimate, RecordSink& sink);

 private:
  Situation last_ = Situation::UNKNOWN;
};

// The record itself (t from estimate.stamp on the session clock).
Record make_situation_record(const SituationEstimate& estimate);

}  // namespace eyecontact
