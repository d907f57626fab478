#include "eyecontact/devices/ptu/conversions.hpp"

#include <cmath>
#include <limits>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact::ptu {

AxisScale AxisScale::from_arcsec_per_pos(double arcsec_per_pos) {
  return AxisScale{deg_to_rad(arcsec_per_pos / 3600.0)};
}

std::int32_t AxisScale::to_pos(double rad) const {
  const double p = std::round(to_pos_exact(rad));
  if (!std::isfinite(p)) return 0;
  constexpr double kLo = std::numeric_limits<std::int32_t>::min();
  constexpr double kHi = std::numeric_limits<std::int32_t>::max();
  if (p <= kLo) return std::numeric_limits<std::int32_t>::min();
  if (p >= kHi) return std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(p);
}

}  // namespace eyecontact::ptu
