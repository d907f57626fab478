#pragma once
// The messages that travel between the daemon's threads. Plain, fixed-size, trivially copyable
// values: they go through lock-free queues sized at start-up, so nothing here may own heap memory.
// Angles in radians, lengths in metres, stamps on the session clock.

#include <array>
#include <cstdint>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact {

// One laser scan as the URG-04LX delivers it: a range per step, in millimetres; values 0..19 are
// the sensor's error codes (docs/protocols.md A8), not distances.
struct LaserScan {
  static constexpr std::size_t kMaxSteps = 769;  // URG-04LX steps 0..768
  Nanos stamp{0};             // host time of the scan (sensor clock mapped to the host)
  Nanos received{0};          // host time its last bytes arrived (the ROS 2 bridge's latency)
  std::uint32_t sensor_ms = 0;  // the sensor's 24-bit millisecond clock
  std::uint32_t seq = 0;
  std::uint16_t first_step = 0;
  std::uint16_t count = 0;
  std::array<std::uint16_t, kMaxSteps> ranges_mm{};
};

// A tracked person's body (BTM): ellipse centre and orientation in the room frame.
struct BodyEstimate {
  std::uint32_t id = 0;
  Pose2 pose;                // x_m, y_m, yaw_rad = body orientation θ
  double distance_m = 0.0;   // from the laser
  double confidence = 0.0;   // 0..1
};

// Up to two people (paper Table 1).
struct BodySet {
  static constexpr std::size_t kMaxBodies = 2;
  Nanos stamp{0};
  std::uint8_t count = 0;
  std::array<BodyEstimate, kMaxBodies> bodies{};
};

// The person's head (HDTM), room frame.
struct HeadObservation {
  Nanos stamp{0};
  bool visible = false;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
  double confidence = 0.0;
};

// The SRM's verdict: the raw class of this frame and the recognised (debounced) situation.
struct SituationEstimate {
  Nanos stamp{0};
  Situation raw = Situation::UNKNOWN;
  Situation recognised = Situation::UNKNOWN;
  double alpha_rad = 0.0, beta_rad = 0.0, theta_rad = 0.0;
};

// FDM (paper §4.3): does a face on the forehead camera look at the robot? `crossing` is the
// debounced verdict ("gaze crossing"), from the forehead-camera pipeline or the simulator.
struct GazeObservation {
  Nanos stamp{0};
  bool crossing = false;
  double confidence = 0.0;
};

// What the robot's outputs actually did, each reported by its own device (the virtual
// participant perceives these, never what the behaviour intended; the head's motion it reads
// from the PTU itself). The speaker: its audio started sounding (or stopped) at `stamp`.
struct SpeechHeard {
  Nanos stamp{0};
  bool sounding = false;
  std::uint32_t seq = 0;  // the utterance (the FSM's command seq)
};
// The eye display: the frame shown at `stamp`, by its eyelid closure (0 open … 1 closed).
struct EyesShown {
  Nanos stamp{0};
  double lid_closure = 0.0;
};

// What the loop asks of the pan-tilt unit.
struct PtuCommand {
  enum class Kind : std::uint8_t { kMoveTo, kHalt, kHome };
  Kind kind = Kind::kHalt;
  std::uint32_t seq = 0;
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  double speed_rad_s = 0.0;
  // Starts the motion meter (PtuMeter) at this command: the first move of a head action.
  bool start_meter = false;
};

// The head motion as the PTU feedback measured it, from the command that started the meter
// (PtuCommand::start_meter) to now: the pan's extremes and its peak speed. Each speed is taken
// over at least kMinSpan of feedback and over the longest time its two samples can lie apart
// (from the older question to the newer answer), so it is a lower bound of the true speed that
// no scheduling delay can inflate; on a pty it is exact to well under 1 %, on a 9600 bit/s line
// (≈ 25 ms a poll) it reads up to ≈ 20 % low.
struct PtuMeter {
  static constexpr Nanos kMinSpan = std::chrono::milliseconds(100);
  std::uint32_t seq = 0;          // the PtuCommand that started it (0 = none yet)
  std::uint32_t samples = 0;      // feedback samples since
  double pan_min_rad = 0.0;
  double pan_max_rad = 0.0;
  double peak_speed_rad_s = 0.0;  // |pan speed|, the highest so far
  double swing_rad() const { return pan_max_rad - pan_min_rad; }
};

// What the PTU driver reports back.
struct PtuState {
  Nanos stamp{0};
  bool connected = false;
  bool moving = false;
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  std::uint32_t last_seq = 0;  // last command the unit acknowledged
  PtuMeter meter;
};

}  // namespace eyecontact
