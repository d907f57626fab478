#pragma once
// Shared set-up of the sim tests: the embedded simulation config (config/sim.yaml) and its room.

#include <string>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/sim/room.hpp"

namespace eyecontact::sim::test {

inline Config sim_config() { return parse_config(std::string(embedded::kSimYaml), "sim.yaml"); }

inline constexpr double kDt = 1.0 / 30.0;  // the loop's 30 Hz (paper §4.2)

inline constexpr Situation kSituations[] = {Situation::CFOV, Situation::NPFOV, Situation::FPFOV,
                                            Situation::OFOV};

}  // namespace eyecontact::sim::test
