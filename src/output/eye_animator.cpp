#include "eyecontact/output/eye_animator.hpp"

namespace eyecontact::output {

void EyeAnimator::apply(const EyeCommand& c) {
  pan_rad_ = c.gaze_pan_rad;
  tilt_rad_ = c.gaze_tilt_rad;
  if (!c.blink) {
    blinking_ = false;
    return;
  }
  if (have_seq_ && c.blink_seq == seq_) return;  // the same action: keep its timeline
  have_seq_ = true;
  seq_ = c.blink_seq;
  BlinkParams p = defaults_;
  if (c.blink_duration_s > 0.0) p.duration_s = c.blink_duration_s;
  animation_ = BlinkAnimation(p);
  blink_start_ = c.stamp;
  blinking_ = true;
  ++blinks_started_;
}

EyePose EyeAnimator::pose_at(Nanos now) {
  EyePose pose{pan_rad_, tilt_rad_, 0.0};
  if (blinking_) {
    const Nanos t = now - blink_start_;
    if (animation_.finished(t)) {
      blinking_ = false;
    } else {
      pose.closure = animation_.closure_at(t);
    }
  }
  return pose;
}

}  // namespace eyecontact::output
