#pragma once
#include <string_view>

namespace eyecontact {
// "0.1.0" or "0.1.0+g1a2b3c4" when built from a git checkout.
extern const std::string_view kVersion;
}  // namespace eyecontact
