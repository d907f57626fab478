#include "eyecontact/core/random.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact {

namespace {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Φ⁻¹(p): a rational start (Abramowitz & Stegun 26.2.23, |error| < 4.5e-4), then Newton's method
// on Φ(z) − p, which converges to double precision in a few steps from there.
double inverse_normal_cdf(double p) {
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                     (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  if (p < 0.5) z = -z;
  const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * 3.14159265358979323846);
  for (int i = 0; i < 6; ++i) {
    const double density = inv_sqrt_2pi * std::exp(-0.5 * z * z);
    const double step = (normal_cdf(z) - p) / density;
    z -= step;
    if (std::abs(step) < 1e-12) break;
  }
  return z;
}

}  // namespace

NormalTable::NormalTable() {
  const double edge = 0.5 / kCells;  // the outermost cells stop at 1/8192 from 0 and 1
  for (int k = 0; k <= kCells; ++k) {
    const double u = std::clamp(static_cast<double>(k) / kCells, edge, 1.0 - edge);
    q_[static_cast<std::size_t>(k)] = static_cast<float>(inverse_normal_cdf(u));
  }
  q_[static_cast<std::size_t>(kCells / 2)] = 0.0F;  // exactly symmetric about 0
  for (int k = 0; k < kCells / 2; ++k) {
    q_[static_cast<std::size_t>(kCells - k)] = -q_[static_cast<std::size_t>(k)];
  }
}

const NormalTable& NormalTable::get() {
  static const NormalTable table;
  return table;
}

}  // namespace eyecontact
