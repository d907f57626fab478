#pragma once
// BTM: turns laser scans into tracked bodies (issue 4). Deterministic: same scans, same seed,
// same bodies. Runs on the particle-filter thread (or inline in lockstep simulation).

#include "eyecontact/core/observations.hpp"

namespace eyecontact {

class BodyTracker {
 public:
  virtual ~BodyTracker() = default;
  virtual void update(const LaserScan& scan, BodySet& out) = 0;
  // The HDTM's head yaw (room frame) while it sees the face: the ellipse cannot tell front from
  // back, the face can. For the next update's target track.
  virtual void set_heading_hint(double yaw_rad, double confidence) = 0;
};

}  // namespace eyecontact
