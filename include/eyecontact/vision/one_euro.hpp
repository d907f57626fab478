#pragma once
// The One-Euro filter (Casiez, Roussel, Vogel, CHI 2012): a low-pass filter whose cut-off rises
// with the signal's speed, so a still head is smooth and a turning head lags little. Used on the
// head pose (angles unwrapped by the caller). Pure: the output depends only on the samples and
// their stamps.

#include <cmath>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact::vision {

class OneEuroFilter {
 public:
  OneEuroFilter(double min_cutoff_hz = 1.5, double beta = 0.3, double d_cutoff_hz = 1.0)
      : min_cutoff_hz_(min_cutoff_hz), beta_(beta), d_cutoff_hz_(d_cutoff_hz) {}

  double operator()(double x, Nanos stamp) {
    if (!have_) {
      have_ = true;
      x_ = x;
      dx_ = 0.0;
      last_ = stamp;
      return x_;
    }
    const double dt = to_seconds(stamp - last_);
    last_ = stamp;
    if (dt <= 0.0) return x_;  // the same stamp twice: keep the value
    const double dx = (x - x_) / dt;
    dx_ += alpha(d_cutoff_hz_, dt) * (dx - dx_);
    const double cutoff = min_cutoff_hz_ + beta_ * std::abs(dx_);
    x_ += alpha(cutoff, dt) * (x - x_);
    return x_;
  }
  void reset() { have_ = false; }
  bool primed() const { return have_; }
  double value() const { return x_; }

 private:
  static double alpha(double cutoff_hz, double dt_s) {
    const double tau = 1.0 / (2.0 * kPi * cutoff_hz);
    return 1.0 / (1.0 + tau / dt_s);
  }
  double min_cutoff_hz_, beta_, d_cutoff_hz_;
  bool have_ = false;
  double x_ = 0.0, dx_ = 0.0;
  Nanos last_{0};
};

}  // namespace eyecontact::vision
