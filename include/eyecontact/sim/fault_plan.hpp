#pragma once
// A planned device fault for a simulated session (`--sim-fault`): which emulated device, what
// goes wrong, when (seconds of session time) and for how long. The emulators carry it out
// (sim/fault_injector.hpp); the daemon has to notice, record and survive it.
//
//   laser:unplug@30+2    the laser's device node vanishes at t = 30 s and is back at 32 s
//                        (a USB-powered URG-04LX reboots: SCIP 1.1 again, timer from 0)
//   ptu:silence@45+3     the PTU stops answering for 3 s
//   laser:garbage@20+1   1 s of noise lines before replies and corrupt scan lines
//   ptu:garbage@50       the same on the PTU line (unsolicited text); duration default 1 s

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace eyecontact::sim {

struct PlannedFault {
  enum class Device { kLaser, kPtu };
  enum class Kind { kUnplug, kSilence, kGarbage };
  Device device = Device::kLaser;
  Kind kind = Kind::kUnplug;
  double at_s = 0.0;   // session time the fault starts
  double for_s = 1.0;  // how long it lasts
};

std::string_view to_string(PlannedFault::Device d);
std::string_view to_string(PlannedFault::Kind k);

// Parses DEVICE:KIND@START[+DURATION]; nullopt with `error` naming what is wrong and the
// allowed values.
std::optional<PlannedFault> parse_planned_fault(std::string_view text, std::string* error);

// The plan's faults in start order; overlapping faults of one device are refused (the second
// would end the first), with `error` naming both.
std::optional<std::vector<PlannedFault>> make_fault_plan(std::vector<PlannedFault> faults,
                                                         std::string* error);

}  // namespace eyecontact::sim
