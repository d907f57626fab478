#pragma once
// Hokuyo URG-04LX facts, named after the datasheet / the sensor's own PP reply
// (docs/protocols.md A6, A8). Drivers should still read PP at start-up; these are the values an
// emulator reports and the defaults a driver falls back on.

#include <chrono>
#include <cstdint>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact::scip {

inline constexpr int kUrg04lxStepsPerRev = 1024;  // ARES: 1024 steps per 360° (A8)
inline constexpr int kUrg04lxFirstMeasuredStep = 44;  // AMIN (A8)
inline constexpr int kUrg04lxLastMeasuredStep = 725;  // AMAX (A8)
inline constexpr int kUrg04lxFrontStep = 384;  // AFRT: straight ahead (A8)
inline constexpr int kUrg04lxMaxStep = 768;  // last step incl. the dead zone (A8)
inline constexpr int kUrg04lxStepCount = kUrg04lxMaxStep + 1;  // 769 steps 0..768
inline constexpr int kUrg04lxMeasuredSteps =
    kUrg04lxLastMeasuredStep - kUrg04lxFirstMeasuredStep + 1;  // 682 (A8, not 683)
inline constexpr std::uint16_t kUrg04lxDminMm = 20;  // DMIN; smaller values are error codes (A8)
inline constexpr std::uint16_t kUrg04lxDmaxMm = 5600;  // DMAX (A6)
inline constexpr int kUrg04lxScanRpm = 600;  // SCAN (A6): 10 scans/s
inline constexpr Nanos kUrg04lxScanPeriod = std::chrono::milliseconds(60'000 / kUrg04lxScanRpm);
// The sensor timer is 24 bits of milliseconds and wraps every 2^24 ms ≈ 4.66 h (A7).
inline constexpr std::uint32_t kUrg04lxTimerMask = 0xFF'FFFF;
// Factory default bit rate, also after RS (A1).
inline constexpr std::uint32_t kUrg04lxDefaultBitRate = 19200;

// Angle of a step in the sensor frame: 0 straight ahead (AFRT), counter-clockwise positive
// seen from above (A8: angle(step) = (step − 384)·2π/1024).
constexpr double urg04lx_step_to_rad(int step) {
  return static_cast<double>(step - kUrg04lxFrontStep) * (2.0 * kPi / kUrg04lxStepsPerRev);
}

}  // namespace eyecontact::scip
