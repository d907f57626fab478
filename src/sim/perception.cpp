#include "eyecontact/sim/perception.hpp"

#include <cmath>

namespace eyecontact::sim {

std::array<bool, 4> RobotPerception::perceive(const RobotOutputs& o) {
  const double speed = std::abs(o.pan_velocity_rad_s);
  const double off = angle_diff(o.participant_pan_rad, o.pan_rad);  // how far from facing them
  if (speed > kMovingRadS) {
    const int dir = o.pan_velocity_rad_s > 0.0 ? 1 : -1;
    if (!in_motion_) {
      in_motion_ = true;
      reversed_ = false;
      turning_toward_ = std::abs(off) > kFacingRad;
    } else if (dir != direction_) {
      reversed_ = true;
    }
    direction_ = dir;
    last_moving_ = o.now;
  } else if (in_motion_ && o.now - last_moving_ >= kStill) {
    in_motion_ = false;
  }
  // Moving toward them: the velocity has the sign of the remaining angle.
  const bool toward = in_motion_ && speed > kMovingRadS && off * o.pan_velocity_rad_s > 0.0;
  if (o.lid_closure >= 0.5) {
    blinked_ = true;
    last_closed_ = o.now;
  } else if (blinked_ && o.now - last_closed_ > kBlinkMemory) {
    blinked_ = false;
  }
  std::array<bool, 4> acting{};
  acting[0] = turning_toward_ && toward && !reversed_;  // HT
  acting[1] = in_motion_ && reversed_;                   // HS
  acting[2] = o.speech_sounding;                         // RT
  acting[3] = blinked_;                                  // BLINK
  return acting;
}

}  // namespace eyecontact::sim
