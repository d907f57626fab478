#pragma once
// What the virtual participant perceives of the robot, from what the robot's output devices
// actually did — never from what its behaviour intended: the head from the PTU's own position
// and velocity, speech from the audio the speaker produced, blinks from the eye display's frames.
// A PTU that never moved did not turn its head; a speaker that failed said nothing.
//
// Head motion (paper §4.3's HT and HS, as a person would tell them apart):
//   - the head moves while its pan speed exceeds kMovingRadS; a motion ends after kStill of rest;
//   - a head that moves toward the participant, when it did not face them as the motion began
//     (more than kFacingRad off), is turning toward them: HT while it moves that way;
//   - a motion that reverses its direction is a shake: HS from the first reversal to its end;
//   - a head that turns away from them (AWAY) is neither.
// Speech: RT while the speaker reports audio sounding. Blinks: BLINK while a frame with the lids
// at least half closed was shown within the last kBlinkMemory (one blink a second, paper
// Table 1, reads as one blinking spell).
// Deterministic: plain inputs, no clock reads.

#include <array>
#include <cstdint>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact::sim {

struct RobotOutputs {
  Nanos now{0};
  double pan_rad = 0.0;             // the PTU's pan from pan zero (its measured position)
  double pan_velocity_rad_s = 0.0;  // … and velocity
  // Direction from the robot head to the participant's head, relative to pan zero (so the head
  // faces them at pan_rad == participant_pan_rad).
  double participant_pan_rad = 0.0;
  bool speech_sounding = false;  // the speaker's report
  double lid_closure = 0.0;      // the eye display's last frame (0 open … 1 closed)
};

class RobotPerception {
 public:
  static constexpr double kMovingRadS = deg_to_rad(20.0);
  static constexpr Nanos kStill = std::chrono::milliseconds(300);
  static constexpr double kFacingRad = deg_to_rad(15.0);
  static constexpr Nanos kBlinkMemory = std::chrono::milliseconds(1200);

  // acting[i] for the participant, indexed by Action (HT, HS, RT, BLINK).
  std::array<bool, 4> perceive(const RobotOutputs& o);

  bool head_moving() const { return in_motion_; }

 private:
  bool in_motion_ = false;
  bool turning_toward_ = false;  // the motion began off the participant
  bool reversed_ = false;
  int direction_ = 0;            // sign of the pan velocity while moving
  Nanos last_moving_{0};
  bool blinked_ = false;
  Nanos last_closed_{0};
};

}  // namespace eyecontact::sim
