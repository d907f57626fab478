#pragma once
// EyeCommand and EyeAnimator: what the loop asks of the eyes, and the pure state that turns the
// latest command into the eye pose of any frame time. Deterministic, no thread: the threaded
// EyeDisplay and a lockstep simulation use the same animator.

#include <cstdint>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/output/blink_animation.hpp"
#include "eyecontact/output/eye_renderer.hpp"

namespace eyecontact::output {

// The whole eye state the loop wants, not a delta: a LatestBox may drop older commands safely.
struct EyeCommand {
  double gaze_pan_rad = 0.0;       // gaze relative to the head: pan > 0 toward the robot's left
  double gaze_tilt_rad = 0.0;      // tilt > 0 up
  bool blink = false;              // true while a BLINK action runs; false opens the eyes at once
  std::uint32_t blink_seq = 0;     // a new value with blink = true starts a new BLINK action
                                   // (use the FSM's command seq)
  double blink_duration_s = 0.0;   // of that action; 0 = the configured blink_duration_s
  Nanos stamp{};                   // session clock when issued: the BLINK's time zero
};

class EyeAnimator {
 public:
  explicit EyeAnimator(const BlinkParams& blink = {}) : defaults_(blink), animation_(blink) {}

  void apply(const EyeCommand& c);
  EyePose pose_at(Nanos now);           // also ends a BLINK whose time is up
  bool blinking() const { return blinking_; }
  // BLINK actions started since construction.
  std::uint64_t blinks_started() const { return blinks_started_; }

 private:
  BlinkParams defaults_;
  BlinkAnimation animation_;
  double pan_rad_ = 0.0;
  double tilt_rad_ = 0.0;
  bool blinking_ = false;
  bool have_seq_ = false;
  std::uint32_t seq_ = 0;
  Nanos blink_start_{};
  std::uint64_t blinks_started_ = 0;
};

}  // namespace eyecontact::output
