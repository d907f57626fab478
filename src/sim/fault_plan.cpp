#include "eyecontact/sim/fault_plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace eyecontact::sim {

std::string_view to_string(PlannedFault::Device d) {
  return d == PlannedFault::Device::kLaser ? "laser" : "ptu";
}

std::string_view to_string(PlannedFault::Kind k) {
  switch (k) {
    case PlannedFault::Kind::kUnplug: return "unplug";
    case PlannedFault::Kind::kSilence: return "silence";
    case PlannedFault::Kind::kGarbage: return "garbage";
  }
  return "?";
}

namespace {
bool parse_seconds(std::string_view s, double& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc{} && r.ptr == end && std::isfinite(out);
}
}  // namespace

std::optional<PlannedFault> parse_planned_fault(std::string_view text, std::string* error) {
  const auto fail = [&](std::string msg) -> std::optional<PlannedFault> {
    if (error) *error = fmt::format("'{}': {} (form DEVICE:KIND@START[+SECONDS], e.g. "
                                    "laser:unplug@30+2; DEVICE laser|ptu, KIND "
                                    "unplug|silence|garbage)", text, msg);
    return std::nullopt;
  };
  const auto colon = text.find(':');
  const auto at = text.find('@');
  if (colon == std::string_view::npos || at == std::string_view::npos || at < colon)
    return fail("expected DEVICE:KIND@START");
  PlannedFault f;
  const std::string_view device = text.substr(0, colon);
  if (device == "laser") {
    f.device = PlannedFault::Device::kLaser;
  } else if (device == "ptu") {
    f.device = PlannedFault::Device::kPtu;
  } else {
    return fail(fmt::format("unknown device '{}'", device));
  }
  const std::string_view kind = text.substr(colon + 1, at - colon - 1);
  if (kind == "unplug") {
    f.kind = PlannedFault::Kind::kUnplug;
  } else if (kind == "silence") {
    f.kind = PlannedFault::Kind::kSilence;
  } else if (kind == "garbage") {
    f.kind = PlannedFault::Kind::kGarbage;
  } else {
    return fail(fmt::format("unknown fault '{}'", kind));
  }
  std::string_view when = text.substr(at + 1);
  const auto plus = when.find('+');
  if (plus != std::string_view::npos) {
    if (!parse_seconds(when.substr(plus + 1), f.for_s) || f.for_s <= 0.0 || f.for_s > 3600.0)
      return fail("the duration must be a number of seconds in (0, 3600]");
    when = when.substr(0, plus);
  }
  if (!parse_seconds(when, f.at_s) || f.at_s < 0.0 || f.at_s > 86400.0)
    return fail("the start must be a number of seconds in [0, 86400]");
  return f;
}

std::optional<std::vector<PlannedFault>> make_fault_plan(std::vector<PlannedFault> faults,
                                                         std::string* error) {
  std::stable_sort(faults.begin(), faults.end(),
                   [](const PlannedFault& a, const PlannedFault& b) { return a.at_s < b.at_s; });
  for (std::size_t i = 0; i < faults.size(); ++i) {
    for (std::size_t j = i + 1; j < faults.size(); ++j) {
      const PlannedFault& a = faults[i];
      const PlannedFault& b = faults[j];
      if (a.device == b.device && b.at_s < a.at_s + a.for_s) {
        if (error)
          *error = fmt::format("{} faults overlap: {}@{}+{} and {}@{}+{}", to_string(a.device),
                               to_string(a.kind), a.at_s, a.for_s, to_string(b.kind), b.at_s,
                               b.for_s);
        return std::nullopt;
      }
    }
  }
  return faults;
}

}  // namespace eyecontact::sim
