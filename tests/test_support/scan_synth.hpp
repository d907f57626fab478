#pragma once
// Test support for the BTM: ray-casts a URG-04LX scan (steps 44..725, docs/protocols.md A8) of
// elliptic bodies in a rectangular room, with the sensor's range noise (datasheet: ±10 mm below
// 1 m, ±1 % of the distance beyond). Deterministic per seed. Header-only so the simulator can
// lift it later.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/observations.hpp"

namespace eyecontact::test {

// A body at shoulder height: centre, facing direction θ (along b), semi-axes a (shoulders), b.
struct SynthBody {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  double a_m = 0.23, b_m = 0.12;
};

struct SynthRoom {  // axis-aligned walls, room frame
  double x_min_m = -0.5, x_max_m = 6.0, y_min_m = -3.5, y_max_m = 3.5;
};

class ScanSynth {
 public:
  static constexpr int kFirstStep = 44;   // AMIN (A8)
  static constexpr int kLastStep = 725;   // AMAX (A8)
  static constexpr int kFrontStep = 384;  // AFRT (A8)
  static constexpr int kStepsPerRev = 1024;
  static constexpr double kMaxRangeM = 5.6;  // DMAX (A6)

  ScanSynth(Pose2 laser, SynthRoom room, std::uint64_t seed, bool noise = true)
      : laser_(laser), room_(room), rng_(seed), noise_(noise) {}

  // The scan of `bodies`, stamped k·100 ms (10 Hz, A6).
  LaserScan scan(std::span<const SynthBody> bodies, std::uint32_t k) {
    LaserScan s;
    s.stamp = std::chrono::milliseconds(100) * k;
    s.seq = k;
    s.sensor_ms = 100 * k;
    s.first_step = kFirstStep;
    s.count = kLastStep - kFirstStep + 1;
    for (int step = kFirstStep; step <= kLastStep; ++step) {
      const double a = laser_.yaw_rad +
                       static_cast<double>(step - kFrontStep) * (2.0 * kPi / kStepsPerRev);
      const double dx = std::cos(a), dy = std::sin(a);
      double t = wall_hit(dx, dy);
      for (const SynthBody& b : bodies) t = std::min(t, ellipse_hit(b, dx, dy));
      double r_mm = 0.0;
      if (t < kMaxRangeM) {
        const double sigma_m = t < 1.0 ? 0.010 : 0.010 * t;
        const double r_m = t + (noise_ ? sigma_m * gauss_(rng_) : 0.0);
        r_mm = std::clamp(std::round(r_m * 1000.0), 20.0, 5600.0);
      } else {
        r_mm = 0.0;  // no echo: an error code
      }
      s.ranges_mm[static_cast<std::size_t>(step - kFirstStep)] =
          static_cast<std::uint16_t>(r_mm);
    }
    return s;
  }

 private:
  double wall_hit(double dx, double dy) const {
    double t = std::numeric_limits<double>::infinity();
    const double ox = laser_.x_m, oy = laser_.y_m;
    if (dx > 1e-12) t = std::min(t, (room_.x_max_m - ox) / dx);
    if (dx < -1e-12) t = std::min(t, (room_.x_min_m - ox) / dx);
    if (dy > 1e-12) t = std::min(t, (room_.y_max_m - oy) / dy);
    if (dy < -1e-12) t = std::min(t, (room_.y_min_m - oy) / dy);
    return t;
  }
  double ellipse_hit(const SynthBody& b, double dx, double dy) const {
    // Into the body frame: forward (θ) axis has semi-axis b, left axis a.
    const double c = std::cos(b.theta_rad), s = std::sin(b.theta_rad);
    const double ox = laser_.x_m - b.x_m, oy = laser_.y_m - b.y_m;
    const double qx = c * ox + s * oy, qy = -s * ox + c * oy;
    const double ex = c * dx + s * dy, ey = -s * dx + c * dy;
    const double ib2 = 1.0 / (b.b_m * b.b_m), ia2 = 1.0 / (b.a_m * b.a_m);
    const double A = ex * ex * ib2 + ey * ey * ia2;
    const double B = 2.0 * (qx * ex * ib2 + qy * ey * ia2);
    const double C = qx * qx * ib2 + qy * qy * ia2 - 1.0;
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) return std::numeric_limits<double>::infinity();
    const double t = (-B - std::sqrt(disc)) / (2.0 * A);
    return t > 0.0 ? t : std::numeric_limits<double>::infinity();
  }

  Pose2 laser_;
  SynthRoom room_;
  std::mt19937_64 rng_;
  bool noise_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace eyecontact::test
