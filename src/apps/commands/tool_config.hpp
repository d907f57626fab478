#pragma once
// The config of an operator subcommand: --config FILE, or the embedded robot config. A config
// error is printed (file, line, key, allowed values) and the caller exits 78, like the daemon.

#include <iostream>
#include <optional>
#include <string>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"

namespace eyecontact::apps {

inline std::optional<Config> load_tool_config(const std::string& path) {
  try {
    return path.empty() ? parse_config(embedded::kRobotYaml, std::string(embedded::kRobotName))
                        : load_config_file(path);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace eyecontact::apps
