#include "eyecontact/devices/ptu/motion.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact::ptu {
namespace {

constexpr double kEpsPos = 1e-9;

double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

Nanos seconds_to_nanos(double s) {
  return Nanos{static_cast<std::int64_t>(std::ceil(s * 1e9 - 1e-3))};
}

}  // namespace

AxisMotion::State AxisMotion::eval(const Phase& ph, double tau_s) const {
  return {ph.p0 + ph.v0 * tau_s + 0.5 * ph.a * tau_s * tau_s, ph.v0 + ph.a * tau_s};
}

AxisMotion::State AxisMotion::state_at(Nanos t) const {
  if (t <= start_ || n_phases_ == 0) {
    if (n_phases_ == 0) return {final_pos_, 0.0};
    return {start_pos_, phases_[0].v0};
  }
  const double ts = to_seconds(t - start_);
  if (ts >= total_s_) return {final_pos_, 0.0};
  for (std::size_t i = 0; i < n_phases_; ++i) {
    const Phase& ph = phases_[i];
    if (ts < ph.t0_s + ph.dur_s) return eval(ph, ts - ph.t0_s);
  }
  return {final_pos_, 0.0};
}

double AxisMotion::position_at(Nanos t) const { return state_at(t).p; }
double AxisMotion::velocity_at(Nanos t) const { return state_at(t).v; }

Nanos AxisMotion::end_time() const {
  if (n_phases_ == 0) return start_;
  return start_ + seconds_to_nanos(total_s_);
}

void AxisMotion::push(double dur_s, double accel, double& t, State& s) {
  if (!(dur_s > 0.0) || n_phases_ == phases_.size()) return;
  phases_[n_phases_++] = Phase{t, dur_s, s.p, s.v, accel};
  s = eval(phases_[n_phases_ - 1], dur_s);
  t += dur_s;
}

void AxisMotion::stop_at(double pos, Nanos now) {
  start_ = now;
  n_phases_ = 0;
  total_s_ = 0.0;
  final_pos_ = pos;
  start_pos_ = pos;
}

void AxisMotion::move_to(double target_pos, const MotionLimits& limits, Nanos now) {
  State s = state_at(now);
  start_ = now;
  start_pos_ = s.p;
  n_phases_ = 0;
  final_pos_ = target_pos;
  double t = 0.0;

  // Guards against a zero or negative table value rather than dividing by it.
  const double a = std::max(limits.accel_pos_s2, 1e-6);
  const double vmax = std::max(limits.speed_pos_s, 1e-6);
  const double vb = std::clamp(limits.base_pos_s, 0.0, vmax);  // start/stop speed

  double dist = target_pos - s.p;
  if (s.v != 0.0) {
    const double dir_v = sign_of(s.v);
    const double u = std::abs(s.v);
    const double stop_dist = u > vb ? (u * u - vb * vb) / (2.0 * a) : 0.0;
    if (sign_of(dist) != dir_v || stop_dist > std::abs(dist) + kEpsPos) {
      // Moving away, or too fast to stop at the target: brake to the stop speed, stop, replan.
      if (u > vb) push((u - vb) / a, -dir_v * a, t, s);
      s.v = 0.0;
      dist = target_pos - s.p;
    }
  }
  if (std::abs(dist) <= kEpsPos) {
    total_s_ = t;
    return;
  }
  const double d = sign_of(dist);
  double u = std::max(std::abs(s.v), vb);
  s.v = d * u;  // a stepper starts at its base speed without ramping
  if (u > vmax) {
    // Speed lowered on the fly (PS/PD while moving): brake to the new cruise speed.
    // Braking to vmax >= vb covers less than the stopping distance checked above: no overshoot.
    push((u - vmax) / a, -d * a, t, s);
    u = vmax;
    s.v = d * u;
  }
  const double len = std::abs(target_pos - s.p);
  const double acc_full = std::max(0.0, (vmax * vmax - u * u) / (2.0 * a));
  const double dec_full = (vmax * vmax - vb * vb) / (2.0 * a);
  if (acc_full + dec_full <= len) {
    push((vmax - u) / a, d * a, t, s);
    push((len - acc_full - dec_full) / vmax, 0.0, t, s);
    push((vmax - vb) / a, -d * a, t, s);
  } else {
    const double peak = std::sqrt((2.0 * a * len + u * u + vb * vb) / 2.0);
    if (peak >= u) {
      push((peak - u) / a, d * a, t, s);
      push((peak - vb) / a, -d * a, t, s);
    } else if (u > vb) {
      // Cannot stop in time at PA (only after rounding or a lowered speed): brake harder so the
      // axis lands on the target instead of overshooting it.
      const double hard = (u * u - vb * vb) / (2.0 * len);
      push((u - vb) / hard, -d * hard, t, s);
    } else {
      push(len / u, 0.0, t, s);
    }
  }
  total_s_ = t;
}

void AxisMotion::halt(const MotionLimits& limits, Nanos now) {
  const State s = state_at(now);
  const double a = std::max(limits.accel_pos_s2, 1e-6);
  const double vb = std::clamp(limits.base_pos_s, 0.0, std::max(limits.speed_pos_s, 1e-6));
  const double u = std::abs(s.v);
  if (u <= vb) {
    // At or below the start/stop speed a stepper stops on the spot (on a whole position).
    const double p = sign_of(s.v) >= 0.0 ? std::ceil(s.p - kEpsPos) : std::floor(s.p + kEpsPos);
    if (u == 0.0) {
      stop_at(s.p, now);
      return;
    }
    MotionLimits slow = limits;
    slow.speed_pos_s = u;
    move_to(p, slow, now);
    return;
  }
  const double stop = s.p + sign_of(s.v) * (u * u - vb * vb) / (2.0 * a);
  const double whole = sign_of(s.v) > 0.0 ? std::ceil(stop - kEpsPos) : std::floor(stop + kEpsPos);
  MotionLimits keep = limits;
  keep.speed_pos_s = std::max(u, 1e-6);  // do not speed up while halting
  move_to(whole, keep, now);
}

std::optional<Nanos> AxisMotion::exit_time(double lo, double hi, Nanos from) const {
  const auto outside = [&](double p) { return p < lo || p > hi; };
  if (n_phases_ == 0) {
    if (outside(final_pos_)) return from;
    return std::nullopt;
  }
  const double from_s = std::max(0.0, to_seconds(from - start_));
  for (std::size_t i = 0; i < n_phases_; ++i) {
    const Phase& ph = phases_[i];
    const double end_s = ph.t0_s + ph.dur_s;
    if (end_s <= from_s) continue;
    const double tau0 = std::max(0.0, from_s - ph.t0_s);
    if (outside(eval(ph, tau0).p)) return start_ + seconds_to_nanos(ph.t0_s + tau0);
    // Within a phase the velocity keeps its sign, so the position is monotonic: bisect.
    if (!outside(eval(ph, ph.dur_s).p)) continue;
    double a = tau0;
    double b = ph.dur_s;
    for (int k = 0; k < 64; ++k) {
      const double m = 0.5 * (a + b);
      (outside(eval(ph, m).p) ? b : a) = m;
    }
    return start_ + seconds_to_nanos(ph.t0_s + b);
  }
  if (outside(final_pos_)) return end_time();
  return std::nullopt;
}

}  // namespace eyecontact::ptu
