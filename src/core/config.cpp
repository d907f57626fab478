#include "eyecontact/core/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/yaml_text.hpp"

namespace eyecontact {

// ---------------------------------------------------------------------------------------------
// Names

namespace {
constexpr std::array<std::pair<std::string_view, Condition>, 4> kConditions{{
    {"M1", Condition::M1}, {"M2", Condition::M2}, {"M3", Condition::M3}, {"M4", Condition::M4}}};
constexpr std::array<std::pair<std::string_view, Situation>, 5> kSituations{{
    {"CFOV", Situation::CFOV}, {"NPFOV", Situation::NPFOV}, {"FPFOV", Situation::FPFOV},
    {"OFOV", Situation::OFOV}, {"UNKNOWN", Situation::UNKNOWN}}};
// A scripted simulation cannot ask for UNKNOWN: the participant always attends to something.
constexpr std::array<std::pair<std::string_view, Situation>, 4> kScriptedSituations{{
    {"CFOV", Situation::CFOV}, {"NPFOV", Situation::NPFOV}, {"FPFOV", Situation::FPFOV},
    {"OFOV", Situation::OFOV}}};

template <class E, std::size_t N>
std::string_view name_of(const std::array<std::pair<std::string_view, E>, N>& table, E e) {
  for (const auto& [name, value] : table)
    if (value == e) return name;
  return "?";
}
template <class E, std::size_t N>
std::optional<E> value_of(const std::array<std::pair<std::string_view, E>, N>& table,
                          std::string_view s) {
  for (const auto& [name, value] : table)
    if (name == s) return value;
  return std::nullopt;
}
template <class E, std::size_t N>
std::string names_of(const std::array<std::pair<std::string_view, E>, N>& table) {
  std::string out;
  for (const auto& [name, value] : table) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}
}  // namespace

std::string_view to_string(Condition c) { return name_of(kConditions, c); }
std::string_view to_string(Situation s) { return name_of(kSituations, s); }
std::optional<Condition> parse_condition(std::string_view s) { return value_of(kConditions, s); }
std::optional<Situation> parse_situation(std::string_view s) { return value_of(kSituations, s); }

// ---------------------------------------------------------------------------------------------
// Errors

std::string ConfigIssue::to_string() const {
  std::string where = file;
  if (line > 0) where += fmt::format(":{}:{}", line, column);
  if (key.empty()) return fmt::format("{}: {}", where, message);
  return fmt::format("{}: {}: {}", where, key, message);
}

namespace {
std::string join_issues(const std::vector<ConfigIssue>& issues) {
  std::string out;
  for (const auto& i : issues) {
    if (!out.empty()) out += '\n';
    out += i.to_string();
  }
  return out;
}
}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

// ---------------------------------------------------------------------------------------------
// The schema: one walk over every key, shared by the reader and the writer.

namespace {

// Returns why a text value is not allowed, or empty when it is.
using TextCheck = std::string (*)(std::string_view);

}  // namespace

std::string check_identifier(std::string_view s) {
  if (s.empty()) return "must not be empty";
  if (s.size() > 64) return "longer than 64 characters";
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' || ch == '.';
    if (!ok) return "allowed: letters, digits, '_', '-', '.' (it becomes part of folder names)";
  }
  if (s == "." || s == "..") return "'.' and '..' are not allowed";
  return {};
}

namespace {

std::string check_log_levels(std::string_view s) { return logging::check_levels(s); }

std::string check_port(std::string_view s) {
  if (s == "none" || s.front() == '/') return {};
  if (s.rfind("tcp:", 0) == 0) {
    const auto colon = s.rfind(':');
    if (colon > 4 && colon + 1 < s.size() &&
        s.substr(colon + 1).find_first_not_of("0123456789") == std::string_view::npos)
      return {};
    return "allowed: tcp:HOST:PORT with a numeric port";
  }
  return "allowed: an absolute device path, none, or tcp:HOST:PORT";
}

template <class V>
void pose2(V& v, const char* key, Pose2& p, const char* doc) {
  v.section(key, doc, [&] {
    v.number("x_m", p.x_m, -100.0, 100.0, "m", "x in the room frame");
    v.number("y_m", p.y_m, -100.0, 100.0, "m", "y in the room frame");
    v.angle_deg("yaw_deg", p.yaw_rad, -360.0, 360.0, "heading, counter-clockwise from x");
  });
}

template <class V>
void describe(V& v, Config& c) {
  v.section("session", "one experiment session (paper §6.3)", [&] {
    v.choice("condition", c.session.condition, kConditions, "study condition: the method ladder");
    v.text("participant", c.session.participant, "participant id written into session_start",
           check_identifier);
    v.text("log_dir", c.session.log_dir, "session folders are created under this folder");
    v.number("duration_s", c.session.duration_s, 0.1, 86400.0, "s", "session length");
    v.number("observe_s", c.session.observe_s, 0.0, 86400.0, "s",
             "silent tracking before the first episode may start");
  });
  v.section("loop", "the central state-machine tick", [&] {
    v.number("rate_hz", c.loop.rate_hz, 1.0, 1000.0, "Hz", "tick rate (paper: 30 frames/s)");
    v.integer("realtime_priority", c.loop.realtime_priority, 0, 99,
              "SCHED_FIFO priority of the loop thread; 0 = do not ask");
    v.boolean("lock_memory", c.loop.lock_memory, "mlockall() the daemon's memory");
    v.number("overrun_warn_interval_s", c.loop.overrun_warn_interval_s, 0.1, 3600.0, "s",
             "at most one overrun warning per interval");
  });
  v.section("queues", "capacities of the hand-offs between threads (fixed at start-up)", [&] {
    v.integer("scans", c.queues.scans, 2, 1024, "laser scans, laser-capture -> particle-filter");
    v.integer("bodies", c.queues.bodies, 2, 1024, "body estimates, particle-filter -> srm");
    v.integer("heads", c.queues.heads, 2, 1024, "head observations, camera-capture -> srm");
    v.integer("ptu_commands", c.queues.ptu_commands, 2, 1024, "PTU commands, loop -> ptu-driver");
  });
  v.section("record", "the experiment record events.jsonl", [&] {
    v.integer("queue_capacity", c.record.queue_capacity, 64, 65535,
              "records buffered for the writer thread");
    v.number("fsync_interval_s", c.record.fsync_interval_s, 0.0, 60.0, "s",
             "fdatasync at most this often (0 = after every record)");
  });
  v.section("logging", "the operator log", [&] {
    v.text("level", c.logging.level,
           "spdlog levels: trace|debug|info|warn|error|critical|off, optionally per logger "
           "(\"info,laser=debug\"); SPDLOG_LEVEL and --log-level override",
           check_log_levels);
    v.boolean("to_file", c.logging.to_file, "also write operator.log into the session folder");
  });
  v.section("frames", "device poses in the room frame (x forward from the laser, y left)", [&] {
    pose2(v, "laser", c.frames.laser, "URG-04LX scan centre");
    v.number("laser_height_m", c.frames.laser_height_m, 0.0, 3.0, "m", "scan plane height");
    pose2(v, "camera", c.frames.camera, "person-facing camera");
    v.number("camera_height_m", c.frames.camera_height_m, 0.0, 3.0, "m", "camera height");
    pose2(v, "robot_head", c.frames.robot_head, "pan axis of the moving head; yaw = pan 0");
    v.number("robot_head_height_m", c.frames.robot_head_height_m, 0.0, 3.0, "m",
             "eye height of the robot head");
    pose2(v, "forehead_camera", c.frames.forehead_camera,
          "forehead camera relative to the head's pan frame");
  });
  v.section("devices", "the serial devices (a port of none disables the device)", [&] {
    auto device = [&](const char* key, DeviceConfig& d, const char* doc) {
      v.section(key, doc, [&] {
        v.text("port", d.port, "device path, none, or tcp:HOST:PORT (laser only)",
               check_port);
        v.integer("baud", d.baud, 1200, 921600, "bit rate of the serial line");
      });
    };
    device("laser", c.devices.laser, "Hokuyo URG-04LX (SCIP 2.0)");
    device("ptu", c.devices.ptu, "Directed Perception PTU-D46");
    v.boolean("capture", c.devices.capture, "keep laser.scip and ptu.log in the session folder");
  });
  v.section("body", "body tracking (BTM, paper §4.2)", [&] {
    v.number("tracking_distance_m", c.body.tracking_distance_m, 0.5, 5.6, "m",
             "scan points farther from the laser are ignored");
    v.number("shoulder_semi_axis_m", c.body.shoulder_semi_axis_m, 0.1, 0.5, "m",
             "ellipse half-width across the shoulders");
    v.number("depth_semi_axis_m", c.body.depth_semi_axis_m, 0.05, 0.4, "m",
             "ellipse half-depth, front to back");
    v.number("sigma_d_m", c.body.sigma_d_m, 0.005, 0.5, "m",
             "likelihood width: alpha = exp(-d_max^2 / sigma_d_m^2)");
    v.integer("particles", c.body.particles, 20, 10000, "particles per tracked person");
    v.integer("max_tracks", c.body.max_tracks, 1, 2, "people tracked at once");
    v.integer("birth_scans", c.body.birth_scans, 1, 100, "consistent scans before a new track");
    v.integer("death_misses", c.body.death_misses, 1, 1000, "missed scans before a track ends");
    v.angle_deg("max_turn_rate_deg_s", c.body.max_turn_rate_rad_s, 1.0, 720.0,
                "bounded turn rate of a body (deg/s)");
  });
  v.section("sim", "simulation (--sim) only", [&] {
    v.integer("seed", c.sim.seed, std::uint64_t{0}, std::uint64_t{std::numeric_limits<std::int64_t>::max()},
              "random seed: the same seed gives the same session");
    v.choice("situation", c.sim.situation, kScriptedSituations,
             "painting group the virtual participant attends to");
    pose2(v, "person", c.sim.person, "the seated person the laser emulator sees (room frame)");
    v.number("room_depth_m", c.sim.room_depth_m, 1.0, 20.0, "m", "emulated room, along x");
    v.number("room_width_m", c.sim.room_width_m, 1.0, 20.0, "m", "emulated room, along y");
    v.number("homing_s", c.sim.homing_s, 0.0, 60.0, "s", "PTU emulator power-up homing time");
  });
}

// Reads YAML into the typed config, collecting every problem with its position.
class Reader {
 public:
  Reader(YAML::Node root, std::string file, std::vector<ConfigIssue>& issues)
      : file_(std::move(file)), issues_(issues) {
    frames_.push_back(Frame{std::move(root), "", {}});
  }

  void finish_root() { check_unknown(frames_.back()); }

  template <class F>
  void section(const char* key, const char*, F&& body) {
    YAML::Node n = child(key);
    if (!n) return;
    if (!n.IsMap()) {
      issue(n, path(key), "must be a mapping of keys (a section), not a value");
      return;
    }
    frames_.push_back(Frame{n, path(key), {}});
    body();
    check_unknown(frames_.back());
    frames_.pop_back();
  }

  void number(const char* key, double& value, double lo, double hi, const char* unit,
              const char*) {
    YAML::Node n = scalar(key);
    if (!n) return;
    double v = 0;
    if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      issue(n, path(key), fmt::format("'{}' is not a number; allowed: {} … {} {}", n.Scalar(),
                                       lo, hi, unit));
      return;
    }
    if (v < lo || v > hi) {
      issue(n, path(key), fmt::format("{} is out of range; allowed: {} … {} {}", n.Scalar(), lo,
                                       hi, unit));
      return;
    }
    value = v;
  }

  void angle_deg(const char* key, double& value_rad, double lo_deg, double hi_deg, const char*) {
    double deg = rad_to_deg(value_rad);
    const double before = deg;
    number(key, deg, lo_deg, hi_deg, "deg", "");
    if (deg != before) value_rad = deg_to_rad(deg);
  }

  template <class T>
  void integer(const char* key, T& value, T lo, T hi, const char*) {
    YAML::Node n = scalar(key);
    if (!n) return;
    long long v = 0;
    const std::string& s = n.Scalar();
    const bool digits = !s.empty() && std::all_of(s.begin() + (s[0] == '-' ? 1 : 0), s.end(),
                                                  [](char ch) { return ch >= '0' && ch <= '9'; });
    if (!digits || !YAML::convert<long long>::decode(n, v)) {
      issue(n, path(key), fmt::format("'{}' is not a whole number; allowed: {} … {}", s, lo, hi));
      return;
    }
    if (v < static_cast<long long>(lo) || static_cast<unsigned long long>(v) > static_cast<unsigned long long>(hi) || (v < 0 && lo >= T{0})) {
      issue(n, path(key), fmt::format("{} is out of range; allowed: {} … {}", s, lo, hi));
      return;
    }
    value = static_cast<T>(v);
  }

  void boolean(const char* key, bool& value, const char*) {
    YAML::Node n = scalar(key);
    if (!n) return;
    const std::string& s = n.Scalar();
    if (s == "true") value = true;
    else if (s == "false") value = false;
    else issue(n, path(key), fmt::format("'{}' is not a boolean; allowed: true, false", s));
  }

  void text(const char* key, std::string& value, const char*, TextCheck check = nullptr) {
    YAML::Node n = scalar(key);
    if (!n) return;
    if (n.Scalar().empty()) {
      issue(n, path(key), "must not be empty");
      return;
    }
    if (check) {
      if (std::string why = check(n.Scalar()); !why.empty()) {
        issue(n, path(key), fmt::format("'{}': {}", n.Scalar(), why));
        return;
      }
    }
    value = n.Scalar();
  }

  template <class E, std::size_t N>
  void choice(const char* key, E& value, const std::array<std::pair<std::string_view, E>, N>& table,
              const char*) {
    YAML::Node n = scalar(key);
    if (!n) return;
    if (auto v = value_of(table, n.Scalar())) {
      value = *v;
    } else {
      issue(n, path(key),
            fmt::format("'{}' is not one of the allowed values: {}", n.Scalar(), names_of(table)));
    }
  }

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> seen;
  };

  std::string path(const char* key) const {
    const std::string& p = frames_.back().path;
    return p.empty() ? std::string(key) : p + "." + key;
  }

  // The child node for key in the current section, or an invalid node when absent.
  YAML::Node child(const char* key) {
    Frame& f = frames_.back();
    f.seen.insert(key);
    if (!f.node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  YAML::Node scalar(const char* key) {
    YAML::Node n = child(key);
    if (!n.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    if (n.IsNull()) {
      issue(n, path(key), "has no value");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    if (!n.IsScalar()) {
      issue(n, path(key), "must be a single value, not a list or a section");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    return n;
  }

  void check_unknown(const Frame& f) {
    if (!f.node.IsMap()) return;
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
      if (f.seen.count(k)) continue;
      std::string allowed;
      for (const auto& s : f.seen) allowed += (allowed.empty() ? "" : ", ") + s;
      issue(it->first, f.path.empty() ? k : f.path + "." + k,
            fmt::format("unknown key; allowed keys here: {}", allowed));
    }
  }

  void issue(const YAML::Node& n, std::string key, std::string message) {
    const YAML::Mark m = n.Mark();
    issues_.push_back(ConfigIssue{file_, m.is_null() ? 0 : m.line + 1,
                                  m.is_null() ? 0 : m.column + 1, std::move(key),
                                  std::move(message)});
  }

  std::string file_;
  std::vector<ConfigIssue>& issues_;
  std::vector<Frame> frames_;
};

// Writes the typed config back as YAML, one comment per key.
class Writer {
 public:
  Writer() {
    out_.SetDoublePrecision(12);
    out_ << YAML::BeginMap;
  }
  std::string finish() {
    out_ << YAML::EndMap;
    return std::string(out_.c_str()) + "\n";
  }

  template <class F>
  void section(const char* key, const char* doc, F&& body) {
    out_ << YAML::Key << key << YAML::Comment(doc) << YAML::Value << YAML::BeginMap;
    body();
    out_ << YAML::EndMap;
  }
  void number(const char* key, double& value, double, double, const char* unit, const char* doc) {
    emit(key, value, fmt::format("{} ({})", doc, unit));
  }
  void angle_deg(const char* key, double& value_rad, double, double, const char* doc) {
    emit(key, rad_to_deg(value_rad), doc);
  }
  template <class T>
  void integer(const char* key, T& value, T, T, const char* doc) {
    emit(key, value, doc);
  }
  void boolean(const char* key, bool& value, const char* doc) { emit(key, value, doc); }
  void text(const char* key, std::string& value, const char* doc, TextCheck = nullptr) {
    emit(key, value, doc);
  }
  template <class E, std::size_t N>
  void choice(const char* key, E& value, const std::array<std::pair<std::string_view, E>, N>& table,
              const char* doc) {
    emit(key, std::string(name_of(table, value)), fmt::format("{}; one of {}", doc, names_of(table)));
  }

 private:
  template <class T>
  void emit(const char* key, const T& value, const std::string& doc) {
    out_ << YAML::Key << key << YAML::Value << value << YAML::Comment(doc);
  }
  YAML::Emitter out_;
};

}  // namespace

YAML::Node load_yaml_text(std::string_view text, const std::string& source) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError({ConfigIssue{source, e.mark.is_null() ? 0 : e.mark.line + 1,
                                   e.mark.is_null() ? 0 : e.mark.column + 1, "",
                                   "YAML syntax error: " + e.msg}});
  }
}

Config parse_config(std::string_view yaml_text, const std::string& source) {
  Config c;
  std::vector<ConfigIssue> issues;
  const YAML::Node root = load_yaml_text(yaml_text, source);
  if (root.IsNull() || !root.IsDefined()) return c;  // an empty file means all defaults
  if (!root.IsMap()) {
    const YAML::Mark m = root.Mark();
    issues.push_back(ConfigIssue{source, m.line + 1, m.column + 1, "",
                                 "the top level must be a mapping of sections (session, loop, …)"});
    throw ConfigError(std::move(issues));
  }
  Reader reader(root, source, issues);
  describe(reader, c);
  reader.finish_root();
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return c;
}

Config load_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError({ConfigIssue{path, 0, 0, "", "cannot open the config file for reading"}});
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

std::string emit_config(const Config& config) {
  Config copy = config;  // describe() takes non-const references; the writer only reads them
  Writer w;
  describe(w, copy);
  return w.finish();
}

}  // namespace eyecontact
