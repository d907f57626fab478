#pragma once
// Where laser scans come from: the URG-04LX driver on a serial port, a capture file in replay, or
// the emulator in simulation (issue 3). The laser-capture thread calls read() in a loop.

#include <chrono>

#include "eyecontact/core/observations.hpp"

namespace eyecontact {

class LaserSource {
 public:
  virtual ~LaserSource() = default;
  // Waits up to `timeout` for the next scan. True with `out` filled, false on timeout. Device
  // trouble (garbage, unplugged cable) is handled and counted inside; it never throws for it.
  virtual bool read(LaserScan& out, std::chrono::milliseconds timeout) = 0;
};

}  // namespace eyecontact
