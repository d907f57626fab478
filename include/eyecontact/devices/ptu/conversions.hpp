#pragma once
// PTU positions ↔ radians. The scale comes from what the unit reports for PR/TR (arc-seconds per
// position), never from a constant: it depends on model, gearing and step mode (B7).
//
// Sign (docs/protocols.md B7, PTU-D46 manual p. 15, flir_ptu #15): positive pan is to the LEFT, i.e. counter-clockwise seen from
// above, which is the room frame's positive yaw (core/geometry.hpp) — no sign flip for pan.
// Tilt: the manual does not state the sign; we take positive = up (the geometry's positive pitch)
// until a hardware check says otherwise.

#include <cstdint>

namespace eyecontact::ptu {

struct AxisScale {
  double rad_per_pos = 0.0;

  // rad/position = arcsec/3600·π/180 (B7, all drivers).
  static AxisScale from_arcsec_per_pos(double arcsec_per_pos);

  double to_rad(double pos) const { return pos * rad_per_pos; }
  // Nearest whole position, saturated to int32 (a NaN or zero scale gives 0).
  std::int32_t to_pos(double rad) const;
  double to_pos_exact(double rad) const { return rad_per_pos != 0.0 ? rad / rad_per_pos : 0.0; }
};

struct PanTiltScale {
  AxisScale pan;
  AxisScale tilt;
};

}  // namespace eyecontact::ptu
