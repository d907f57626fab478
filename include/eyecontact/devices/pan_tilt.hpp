#pragma once
// The pan-tilt unit as the PTU serial-driver thread sees it (the PTU-D46 driver, or its
// emulator in simulation; issue 3).

#include <chrono>

#include "eyecontact/core/observations.hpp"

namespace eyecontact {

class PanTiltUnit {
 public:
  virtual ~PanTiltUnit() = default;
  // Sends a command; the implementation clamps to the limits the unit reported.
  virtual void command(const PtuCommand& cmd) = 0;
  // Services the link for up to `timeout` (replies, position feedback). True when `out` holds a
  // fresh state.
  virtual bool poll(PtuState& out, std::chrono::milliseconds timeout) = 0;
};

}  // namespace eyecontact
