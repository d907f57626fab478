#pragma once
// HDTM: where head observations come from — the camera pipeline, or a UDP head-pose listener fed
// by an external tracker or the simulator (issue 5). The camera-capture thread calls read().

#include <chrono>

#include "eyecontact/core/observations.hpp"

namespace eyecontact {

class HeadSource {
 public:
  virtual ~HeadSource() = default;
  // Waits up to `timeout` for the next observation (room frame). False on timeout.
  virtual bool read(HeadObservation& out, std::chrono::milliseconds timeout) = 0;
};

}  // namespace eyecontact
