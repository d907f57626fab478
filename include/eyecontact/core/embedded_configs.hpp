#pragma once
// The config files of the repository, compiled in (see cmake/EmbedText.cmake).

#include <string_view>

namespace eyecontact::embedded {
extern const std::string_view kSimYaml;    // config/sim.yaml
extern const std::string_view kRobotYaml;  // config/eyecontact.yaml
inline constexpr std::string_view kSimName = "<embedded config/sim.yaml>";
inline constexpr std::string_view kRobotName = "<embedded config/eyecontact.yaml>";
}  // namespace eyecontact::embedded
