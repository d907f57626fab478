#pragma once
// One axis of the PTU model: a stepper-like trapezoidal profile (docs/protocols.md B9: base
// speed, trapezoidal acceleration, speed bounds), planned analytically so positions are exact at any time and
// the model is deterministic whatever the caller's tick rate.
//
// Profile: a stepper can start and stop instantly at its base (start-up) speed (PB, D46-22), so
// a move jumps to min(base, speed), accelerates at PA up to the desired speed PS, cruises, and
// decelerates back to the start/stop speed at the target. A new target while moving (immediate
// mode, B6) replans from the current position and velocity: if the axis cannot stop in time or
// is moving away, it first decelerates to the start/stop speed, stops, and reverses.

#include <array>
#include <cstddef>
#include <optional>

#include "eyecontact/core/clock.hpp"

namespace eyecontact::ptu {

struct MotionLimits {
  double speed_pos_s = 1000.0;   // desired (cruise) speed, > 0
  double base_pos_s = 1000.0;    // start/stop speed, >= 0
  double accel_pos_s2 = 2000.0;  // > 0
};

class AxisMotion {
 public:
  explicit AxisMotion(double pos = 0.0) : final_pos_(pos), start_pos_(pos) {}

  // Replans at `now` from the state the current plan has then, toward target_pos.
  void move_to(double target_pos, const MotionLimits& limits, Nanos now);
  // Decelerates to a stop as soon as the limits allow (H/HP/HT, B6); ends on a whole position.
  void halt(const MotionLimits& limits, Nanos now);
  // Stops dead at pos (a hard stop, or a reset putting the axis home).
  void stop_at(double pos, Nanos now);

  double position_at(Nanos t) const;
  double velocity_at(Nanos t) const;  // signed, pos/s
  bool moving_at(Nanos t) const { return t < end_time(); }
  Nanos end_time() const;
  double target() const { return final_pos_; }
  // The first time at or after `from` the plan leaves [lo, hi], if it does.
  std::optional<Nanos> exit_time(double lo, double hi, Nanos from) const;

 private:
  struct Phase {
    double t0_s = 0.0;  // from plan start
    double dur_s = 0.0;
    double p0 = 0.0;
    double v0 = 0.0;
    double a = 0.0;
  };
  struct State {
    double p = 0.0;
    double v = 0.0;
  };
  State state_at(Nanos t) const;
  State eval(const Phase& ph, double tau_s) const;
  void push(double dur_s, double accel, double& t, State& s);

  Nanos start_{0};
  std::array<Phase, 8> phases_{};
  std::size_t n_phases_ = 0;
  double total_s_ = 0.0;
  double final_pos_ = 0.0;
  double start_pos_ = 0.0;
};

}  // namespace eyecontact::ptu
