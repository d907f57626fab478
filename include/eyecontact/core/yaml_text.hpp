#pragma once
// Parsing YAML text for any of eyecontact's config files: a syntax error becomes a ConfigError
// that names the source, line and column, like every other config problem.

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>

namespace eyecontact {

// Throws ConfigError on a YAML syntax error.
YAML::Node load_yaml_text(std::string_view text, const std::string& source);

}  // namespace eyecontact
