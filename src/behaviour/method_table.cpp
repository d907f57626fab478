#include "eyecontact/core/yaml_text.hpp"
#include "eyecontact/behaviour/method_table.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace eyecontact {

namespace {
constexpr std::array<std::pair<std::string_view, Action>, 5> kActions{{
    {"HT", Action::HT}, {"HS", Action::HS}, {"RT", Action::RT}, {"BLINK", Action::BLINK},
    {"AWAY", Action::AWAY}}};
constexpr std::array<std::pair<std::string_view, Awareness>, 2> kAwareness{{
    {"BLINK", Awareness::BLINK}, {"WAIT", Awareness::WAIT}}};
// Situations that may hold a ladder (UNKNOWN never starts an action).
constexpr std::array<Situation, 4> kLadderSituations{
    Situation::CFOV, Situation::NPFOV, Situation::FPFOV, Situation::OFOV};
// The FSM keeps an episode's actions in a fixed array (no heap in the tick).
constexpr std::size_t kMaxLadderLength = 8;
constexpr double kMaxAwarenessS = 60.0;
}  // namespace

std::string_view to_string(Action a) {
  for (const auto& [n, v] : kActions)
    if (v == a) return n;
  return "?";
}
std::optional<Action> parse_action(std::string_view s) {
  for (const auto& [n, v] : kActions)
    if (n == s) return v;
  return std::nullopt;
}
std::string_view to_string(Awareness a) {
  for (const auto& [n, v] : kAwareness)
    if (v == a) return n;
  return "?";
}
std::optional<Awareness> parse_awareness(std::string_view s) {
  for (const auto& [n, v] : kAwareness)
    if (n == s) return v;
  return std::nullopt;
}

const MethodSpec* MethodTable::find(std::string_view name) const {
  for (const auto& m : methods)
    if (m.name == name) return &m;
  return nullptr;
}

void MethodTable::put(MethodSpec spec) {
  for (auto& m : methods) {
    if (m.name == spec.name) {
      m = std::move(spec);
      return;
    }
  }
  methods.push_back(std::move(spec));
}

namespace {
MethodSpec uniform(std::string name, std::vector<Action> ladder, Awareness awareness) {
  MethodSpec m;
  m.name = std::move(name);
  for (Situation s : kLadderSituations) m.ladders[situation_index(s)] = ladder;
  m.awareness = awareness;
  return m;
}
}  // namespace

MethodTable default_method_table() {
  using enum Action;
  MethodTable t;
  t.put(uniform("M1", {HT}, Awareness::BLINK));
  t.put(uniform("M2", {HT, HS}, Awareness::BLINK));
  t.put(uniform("M3", {HT, HS, RT}, Awareness::WAIT));
  t.put(uniform("M4", {HT, HS, RT}, Awareness::BLINK));
  return t;
}

// ---------------------------------------------------------------------------------------------
// YAML

namespace {

class Loader {
 public:
  Loader(std::string source, std::vector<ConfigIssue>& issues)
      : source_(std::move(source)), issues_(issues) {}

  void issue(const YAML::Node& n, std::string key, std::string message) {
    const YAML::Mark m = n.Mark();
    issues_.push_back(ConfigIssue{source_, m.is_null() ? 0 : m.line + 1,
                                  m.is_null() ? 0 : m.column + 1, std::move(key),
                                  std::move(message)});
  }

  void root(const YAML::Node& root, MethodTable& table) {
    if (!root.IsMap()) {
      issue(root, "", "the top level must be a mapping with the key `methods`");
      return;
    }
    for (const auto& kv : root) {
      const std::string k = kv.first.Scalar();
      if (k != "methods") {
        issue(kv.first, k, "unknown key; allowed keys here: methods");
        continue;
      }
      if (!kv.second.IsMap()) {
        issue(kv.second, "methods", "must be a mapping of method names (M1, M5, …) to methods");
        continue;
      }
      for (const auto& m : kv.second) {
        const std::string name = m.first.Scalar();
        const std::string key = "methods." + name;
        if (std::string why = check_identifier(name); !why.empty()) {
          issue(m.first, key, fmt::format("'{}' is not a method name: {}", name, why));
          continue;
        }
        MethodSpec spec;
        spec.name = name;
        if (method(m.second, key, spec)) table.put(std::move(spec));
      }
    }
  }

 private:
  bool method(const YAML::Node& n, const std::string& key, MethodSpec& spec) {
    const std::size_t before = issues_.size();
    if (!n.IsMap()) {
      issue(n, key, "must be a mapping with keys awareness, awareness_s, ladder, situations");
      return false;
    }
    bool have_ladder = false;
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      const std::string path = key + "." + k;
      const YAML::Node v = kv.second;
      if (k == "awareness") {
        if (!v.IsScalar()) {
          issue(v, path, "must be a single value: BLINK or WAIT");
        } else if (auto a = parse_awareness(v.Scalar())) {
          spec.awareness = *a;
        } else {
          issue(v, path, fmt::format("'{}' is not one of the allowed values: BLINK, WAIT",
                                     v.Scalar()));
        }
      } else if (k == "awareness_s") {
        double s = 0;
        if (!v.IsScalar() || !YAML::convert<double>::decode(v, s) || !std::isfinite(s)) {
          issue(v, path, fmt::format("'{}' is not a number; allowed: 0 … {} s",
                                     v.IsScalar() ? v.Scalar() : "?", kMaxAwarenessS));
        } else if (s < 0.0 || s > kMaxAwarenessS) {
          issue(v, path, fmt::format("{} is out of range; allowed: 0 … {} s", v.Scalar(),
                                     kMaxAwarenessS));
        } else {
          spec.awareness_s = s;
        }
      } else if (k == "ladder") {
        std::vector<Action> ladder;
        if (actions(v, path, ladder)) {
          for (Situation s : kLadderSituations)
            if (!overridden_[situation_index(s)]) spec.ladders[situation_index(s)] = ladder;
        }
        have_ladder = true;
      } else if (k == "situations") {
        have_ladder = true;
        if (!v.IsMap()) {
          issue(v, path, "must be a mapping of situations (CFOV, NPFOV, FPFOV, OFOV) to ladders");
          continue;
        }
        for (const auto& entry : v) {
          const std::string sk = entry.first.Scalar();
          const std::string spath = path + "." + sk;
          const auto sit = parse_situation(sk);
          if (!sit || *sit == Situation::UNKNOWN) {
            issue(entry.first, spath,
                  "unknown situation; allowed: CFOV, NPFOV, FPFOV, OFOV (UNKNOWN never acts)");
            continue;
          }
          std::vector<Action> ladder;
          if (actions(entry.second, spath, ladder)) {
            spec.ladders[situation_index(*sit)] = std::move(ladder);
            overridden_[situation_index(*sit)] = true;
          }
        }
      } else {
        issue(kv.first, path,
              "unknown key; allowed keys here: awareness, awareness_s, ladder, situations");
      }
    }
    overridden_ = {};
    if (!have_ladder) issue(n, key, "a method needs `ladder` or `situations` (or both)");
    return issues_.size() == before;
  }

  bool actions(const YAML::Node& v, const std::string& path, std::vector<Action>& out) {
    if (!v.IsSequence()) {
      issue(v, path, "must be a list of actions, e.g. [HT, HS, RT]");
      return false;
    }
    if (v.size() > kMaxLadderLength) {
      issue(v, path, fmt::format("{} actions; at most {} are allowed", v.size(), kMaxLadderLength));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const YAML::Node e = v[i];
      const auto a = e.IsScalar() ? parse_action(e.Scalar()) : std::nullopt;
      if (!a || *a == Action::AWAY) {
        issue(e, fmt::format("{}[{}]", path, i),
              fmt::format("'{}' is not an attention action; allowed: HT, HS, RT, BLINK",
                          e.IsScalar() ? e.Scalar() : "?"));
        ok = false;
        continue;
      }
      out.push_back(*a);
    }
    return ok;
  }

  std::string source_;
  std::vector<ConfigIssue>& issues_;
  std::array<bool, kSituationCount> overridden_{};  // `situations` entries beat `ladder`
};

}  // namespace

MethodTable load_method_table(std::string_view yaml_text, const std::string& source,
                              MethodTable base) {
  std::vector<ConfigIssue> issues;
  const YAML::Node root = load_yaml_text(yaml_text, source);
  if (!root.IsDefined() || root.IsNull()) return base;  // empty file: the defaults
  Loader loader(source, issues);
  loader.root(root, base);
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return base;
}

MethodTable load_method_table_file(const std::string& path, MethodTable base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError({ConfigIssue{path, 0, 0, "", "cannot read the method table file"}});
  }
  std::ostringstream text;
  text << in.rdbuf();
  return load_method_table(text.str(), path, std::move(base));
}

}  // namespace eyecontact
