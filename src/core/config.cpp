#include "eyecontact/core/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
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
constexpr std::array<std::pair<std::string_view, bool>, 2> kPtuStepModes{{
    {"full", true}, {"half", false}}};
constexpr std::array<std::pair<std::string_view, SimCamera>, 2> kSimCameras{{
    {"model", SimCamera::kModel}, {"rendered", SimCamera::kRendered}}};
constexpr std::array<std::pair<std::string_view, HeadInput>, 4> kHeadInputs{{
    {"camera", HeadInput::kCamera}, {"udp", HeadInput::kUdp}, {"none", HeadInput::kNone},
    {"ros2", HeadInput::kRos2}}};
constexpr std::array<std::pair<std::string_view, FaceDetectorKind>, 3> kFaceDetectors{{
    {"blazeface", FaceDetectorKind::kBlazeFace}, {"haar", FaceDetectorKind::kHaar},
    {"lbp", FaceDetectorKind::kLbp}}};
constexpr std::array<std::pair<std::string_view, LandmarkKind>, 2> kLandmarkKinds{{
    {"dlib68", LandmarkKind::kDlib68}, {"keypoints", LandmarkKind::kKeypoints}}};
constexpr std::array<std::pair<std::string_view, PoseSolverKind>, 2> kPoseSolvers{{
    {"learned", PoseSolverKind::kLearned}, {"pnp", PoseSolverKind::kPnp}}};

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

std::string check_device_port(std::string_view s) {
  if (s == "none" || (!s.empty() && s.front() == '/')) return {};
  if (s.rfind("tcp:", 0) == 0) {
    const auto colon = s.rfind(':');
    const std::string_view number = colon > 4 ? s.substr(colon + 1) : std::string_view{};
    const bool digits = !number.empty() && number.size() <= 5 &&
                        number.find_first_not_of("0123456789") == std::string_view::npos;
    if (digits) {
      const int port = std::stoi(std::string(number));
      if (port >= 1 && port <= 65535) return {};
    }
    return "allowed: tcp:HOST:PORT with a numeric port 1-65535";
  }
  return "allowed: an absolute device path, none, or tcp:HOST:PORT";
}

namespace {

std::string check_port(std::string_view s) { return check_device_port(s); }

std::string check_log_levels(std::string_view s) { return logging::check_levels(s); }

// An X display name: none, or [host]:display[.screen] (e.g. ":0", ":1.0", "proj:0").
std::string check_display(std::string_view s) {
  if (s == "none") return {};
  const auto colon = s.rfind(':');
  const std::string_view number = colon == std::string_view::npos ? s : s.substr(colon + 1);
  const bool digits = !number.empty() && number.find_first_not_of("0123456789.") ==
                                             std::string_view::npos && number.front() != '.';
  if (colon == std::string_view::npos || !digits)
    return "allowed: none, or an X display such as :0 or :1.0";
  return {};
}

std::string check_not_empty(std::string_view s) {
  return s.empty() ? "must not be empty" : std::string{};
}

// A dotted-quad IPv4 address (the UDP head input binds one address).
std::string check_ipv4(std::string_view s) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= s.size()) {
    const std::size_t dot = std::min(s.find('.', i), s.size());
    const std::string_view part = s.substr(i, dot - i);
    if (part.empty() || part.size() > 3 || part.find_first_not_of("0123456789") != part.npos ||
        std::stoi(std::string(part)) > 255)
      return "allowed: an IPv4 address such as 127.0.0.1 or 0.0.0.0";
    ++parts;
    i = dot + 1;
  }
  return parts == 4 ? std::string{} : "allowed: an IPv4 address such as 127.0.0.1 or 0.0.0.0";
}

}  // namespace

std::optional<ConsoleBind> parse_console_bind(std::string_view s) {
  ConsoleBind b;
  std::string_view port = s;
  if (const std::size_t colon = s.rfind(':'); colon != std::string_view::npos) {
    const std::string_view address = s.substr(0, colon);
    if (!check_ipv4(address).empty()) return std::nullopt;
    b.address = std::string(address);
    port = s.substr(colon + 1);
  }
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != port.npos)
    return std::nullopt;
  b.port = std::stoi(std::string(port));
  if (b.port > 65535) return std::nullopt;
  return b;
}

std::string check_console_bind(std::string_view s) {
  if (s == "none" || parse_console_bind(s)) return {};
  return "allowed: none, PORT or ADDRESS:PORT (an IPv4 address, PORT 0-65535; 0 = any free "
         "port), such as 8080 or 0.0.0.0:8080";
}

bool camera_head_configured(const Config& c) {
  return c.vision.source == HeadInput::kCamera && c.vision.camera.device != "none";
}

bool fdm_configured(const Config& c) { return c.vision.fdm.device != "none"; }

std::string Ipv4Prefix::text() const {
  const std::string dotted = fmt::format("{}.{}.{}.{}", address >> 24, (address >> 16) & 0xff,
                                         (address >> 8) & 0xff, address & 0xff);
  return length == 32 ? dotted : fmt::format("{}/{}", dotted, length);
}

std::optional<std::vector<Ipv4Prefix>> parse_ipv4_prefixes(std::string_view s) {
  std::vector<Ipv4Prefix> out;
  std::size_t i = 0;
  while (i <= s.size()) {
    const std::size_t comma = std::min(s.find(',', i), s.size());
    std::string_view item = s.substr(i, comma - i);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    const std::size_t slash = item.find('/');
    const std::string_view dotted = item.substr(0, slash);
    if (!check_ipv4(dotted).empty()) return std::nullopt;
    Ipv4Prefix p;
    std::size_t j = 0;
    for (int part = 0; part < 4; ++part) {
      const std::size_t dot = std::min(dotted.find('.', j), dotted.size());
      p.address = (p.address << 8) | static_cast<std::uint32_t>(
                                         std::stoi(std::string(dotted.substr(j, dot - j))));
      j = dot + 1;
    }
    if (slash != std::string_view::npos) {
      const std::string_view n = item.substr(slash + 1);
      if (n.empty() || n.size() > 2 || n.find_first_not_of("0123456789") != n.npos)
        return std::nullopt;
      p.length = std::stoi(std::string(n));
      if (p.length > 32) return std::nullopt;
    }
    out.push_back(p);
    i = comma + 1;
  }
  return out;
}

// The ROS 2 bridge (ros2.*): a ROS namespace, an interface, unicast peers.
static std::string check_ros2_namespace(std::string_view s) {
  const char* allowed =
      "allowed: / or /NAME[/NAME…], each NAME a letter then letters, digits or _ (a ROS 2 "
      "namespace), such as /robot1";
  if (s == "/") return {};
  if (s.empty() || s.front() != '/' || s.back() == '/') return allowed;
  std::size_t i = 1;
  while (i <= s.size()) {
    const std::size_t slash = std::min(s.find('/', i), s.size());
    const std::string_view name = s.substr(i, slash - i);
    if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0])) ||
        name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") !=
            name.npos)
      return allowed;
    i = slash + 1;
  }
  return {};
}

static std::string check_ros2_interface(std::string_view s) {
  if (s == "auto" || check_ipv4(s).empty()) return {};
  if (s.size() <= 15 && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                            "0123456789_.-") == s.npos)
    return {};
  return "allowed: auto, a network interface name (such as eth0 or lo) or its IPv4 address";
}

static std::string check_ros2_peers(std::string_view s) {
  const char* allowed =
      "allowed: none (multicast discovery) or IPv4 addresses separated by commas, such as "
      "127.0.0.1 or 10.0.0.7, 10.0.0.8";
  if (s == "none") return {};
  const auto peers = parse_ipv4_prefixes(s);
  if (!peers) return allowed;
  for (const Ipv4Prefix& p : *peers)
    if (p.length != 32) return allowed;
  return {};
}

std::string check_ipv4_prefixes(std::string_view s) {
  return parse_ipv4_prefixes(s)
             ? std::string{}
             : "allowed: IPv4 addresses or prefixes separated by commas, such as 127.0.0.1 or "
               "10.0.0.7, 192.168.1.0/24";
}

namespace {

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
  v.section("console", "the operator console in a browser (docs/console.md)", [&] {
    v.text("bind", c.console.bind,
           "none (off), PORT (127.0.0.1:PORT) or ADDRESS:PORT; --console overrides",
           check_console_bind);
  });
  v.section("ros2", "the ROS 2 DDS bridge (docs/ros2.md)", [&] {
    v.boolean("enabled", c.ros2.enabled,
              "publish and subscribe ROS 2 topics over DDS; false: nothing DDS is started");
    v.integer("domain_id", c.ros2.domain_id, 0, 232, "ROS_DOMAIN_ID of the ROS 2 graph");
    v.text("namespace", c.ros2.name_space, "ROS 2 namespace of the topics: / or /NAME[/NAME…]",
           check_ros2_namespace);
    v.text("interface", c.ros2.interface,
           "network interface for DDS (name or IPv4 address), or auto", check_ros2_interface);
    v.text("peers", c.ros2.peers,
           "unicast discovery peers, IPv4 addresses comma-separated, or none (multicast)",
           check_ros2_peers);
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
    auto line = [&](DeviceConfig& d) {
      v.text("port", d.port, "device path, none, or tcp:HOST:PORT (laser only)", check_port);
      v.integer("baud", d.baud, 1200, 921600, "bit rate of the serial line");
    };
    v.section("laser", "Hokuyo URG-04LX (SCIP 2.0)", [&] { line(c.devices.laser); });
    v.section("ptu", "Directed Perception PTU-D46", [&] {
      line(c.devices.ptu);
      v.angle_deg("accel_deg_s2", c.devices.ptu.accel_rad_s2, 0.0, 100000.0,
                  "acceleration set on both axes at bring-up (PA/TA, deg/s^2); 0 = the unit's");
      v.angle_deg("base_speed_deg_s", c.devices.ptu.base_speed_rad_s, 0.0, 300.0,
                  "start/stop speed set at bring-up (PB/TB, deg/s); 0 = the unit's");
    });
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
             "the track's confidence: alpha = exp(-d_max^2 / sigma_d_m^2)");
    v.integer("particles", c.body.particles, 20, 10000,
              "the most particles per tracked person (KLD-sampling uses 100 … this many)");
    v.integer("max_tracks", c.body.max_tracks, 1, 2, "people tracked at once");
    v.integer("birth_scans", c.body.birth_scans, 1, 100, "consistent scans before a new track");
    v.integer("death_misses", c.body.death_misses, 1, 1000, "missed scans before a track ends");
    v.angle_deg("max_turn_rate_deg_s", c.body.max_turn_rate_rad_s, 1.0, 720.0,
                "bounded turn rate of a body (deg/s)");
  });
  v.section("vision", "head pose (HDTM) and frontal faces (FDM), issue 5", [&] {
    VisionConfig& vc = c.vision;
    v.choice("source", vc.source, kHeadInputs,
             "head observations: the camera pipeline, UDP datagrams, or none");
    v.section("camera", "the person-facing camera (pose in the room: frames.camera)", [&] {
      v.text("device", vc.camera.device,
             "V4L2 device, camera index, video file, or image sequence (printf pattern)",
             check_not_empty);
      v.integer("width_px", vc.camera.width_px, 64, 4096, "requested frame width");
      v.integer("height_px", vc.camera.height_px, 48, 4096, "requested frame height");
      v.number("fps", vc.camera.fps, 1.0, 240.0, "Hz", "requested frame rate");
      v.angle_deg("hfov_deg", vc.camera.hfov_rad, 10.0, 170.0,
                  "horizontal field of view, used when fx_px is 0");
      v.number("fx_px", vc.camera.fx_px, 0.0, 100000.0, "px", "focal length x (0: from hfov)");
      v.number("fy_px", vc.camera.fy_px, 0.0, 100000.0, "px", "focal length y (0: = fx)");
      v.number("cx_px", vc.camera.cx_px, 0.0, 10000.0, "px", "principal point x (0: centre)");
      v.number("cy_px", vc.camera.cy_px, 0.0, 10000.0, "px", "principal point y (0: centre)");
      v.angle_deg("pitch_deg", vc.camera.pitch_rad, -90.0, 90.0, "camera tilt, positive up");
      v.number("reconnect_interval_s", vc.camera.reconnect_interval_s, 0.05, 60.0, "s",
               "how often a lost camera is reopened");
    });
    v.choice("detector", vc.detector, kFaceDetectors, "face detector of the head tracker");
    v.choice("landmarks", vc.landmarks, kLandmarkKinds,
             "dlib68 (fine, non-commercial model) or keypoints (BlazeFace only, coarse)");
    v.boolean("profile_fallback", vc.profile_fallback,
              "profile cascade around a lost face (coarse wide yaw)");
    v.boolean("far_face_search", vc.far_face_search,
              "BlazeFace: the back model looks for small faces the front model missed");
    v.boolean("mirror_landmarks", vc.mirror_landmarks,
              "dlib68: average the fit with the mirrored face's (less pose noise, +1 fit)");
    v.choice("pose", vc.pose, kPoseSolvers,
             "head pose from the landmarks: pnp (solvePnP on the mean face) or learned (the "
             "built-in correction trained on rendered heads)");
    v.section("models", "model files (tools/fetch-models, tools/install-deps)", [&] {
      v.text("blazeface", vc.models.blazeface, "BlazeFace front 128x128 ONNX", check_not_empty);
      v.text("blazeface_back", vc.models.blazeface_back, "BlazeFace back 256x256 ONNX",
             check_not_empty);
      v.text("dlib68", vc.models.dlib68, "dlib 68-point shape predictor", check_not_empty);
      v.text("haar", vc.models.haar, "Haar frontal-face cascade", check_not_empty);
      v.text("lbp", vc.models.lbp, "LBP frontal-face cascade", check_not_empty);
      v.text("profile", vc.models.profile, "profile-face cascade", check_not_empty);
    });
    v.number("score_threshold", vc.score_threshold, 0.05, 0.999, "",
             "BlazeFace detection score threshold");
    v.integer("min_face_px", vc.min_face_px, 12, 2000,
              "smallest face box, pixels (one down to half of it must be found again up close)");
    v.number("roi_scale", vc.roi_scale, 1.2, 5.0, "", "tracking region, times the last face box");
    v.integer("hold_frames", vc.hold_frames, 0, 300,
              "frames a lost head is held before it is reported not visible");
    v.angle_deg("wide_yaw_deg", vc.wide_yaw_rad, 10.0, 90.0,
                "beyond this |yaw| the pose is reported coarse");
    v.number("filter_min_cutoff_hz", vc.filter_min_cutoff_hz, 0.01, 100.0, "Hz",
             "One-Euro filter: cut-off at rest");
    v.number("filter_beta", vc.filter_beta, 0.0, 100.0, "", "One-Euro filter: speed coefficient");
    v.section("udp", "head-pose datagrams from another tracker (vision.source: udp)", [&] {
      v.text("bind", vc.udp.bind, "IPv4 address to listen on", check_ipv4);
      v.integer("port", vc.udp.port, 1, 65535, "UDP port");
      v.text("allow_from", vc.udp.allow_from,
             "trackers that may send: IPv4 addresses or prefixes, comma-separated",
             check_ipv4_prefixes);
    });
    v.section("fdm", "frontal-face detection on the forehead camera (FDM)", [&] {
      v.text("device", vc.fdm.device, "forehead camera (as vision.camera.device), or none",
             check_not_empty);
      v.choice("detector", vc.fdm.detector, kFaceDetectors,
               "blazeface (with pose thresholds) or the paper's haar cascade");
      v.angle_deg("hfov_deg", vc.fdm.hfov_rad, 10.0, 170.0, "forehead camera field of view");
      v.angle_deg("max_yaw_deg", vc.fdm.max_yaw_rad, 1.0, 90.0,
                  "frontal: |yaw| relative to the line of sight");
      v.angle_deg("max_pitch_deg", vc.fdm.max_pitch_rad, 1.0, 90.0,
                  "frontal: |pitch| relative to the line of sight");
      v.integer("on_frames", vc.fdm.on_frames, 1, 300, "frontal frames before a face looks");
      v.integer("off_frames", vc.fdm.off_frames, 1, 300, "other frames before it stops");
    });
  });
  v.section("output", "the robot's eyes (EBM) and speech (RT)", [&] {
    v.section("eyes", "CG eyes for the projector (EBM, paper §4.3)", [&] {
      v.text("display", c.output.eyes.display,
             "X display of the full-screen eye window, or none (headless)", check_display);
      v.integer("width_px", c.output.eyes.width_px, 64, 7680, "frame width (projector)");
      v.integer("height_px", c.output.eyes.height_px, 64, 4320, "frame height (projector)");
      v.number("fps", c.output.eyes.fps, 1.0, 120.0, "Hz", "render rate of the eyes");
      v.boolean("record_video", c.output.eyes.record_video,
                "record eyes.avi (MJPG) into the session folder");
      v.boolean("mirror", c.output.eyes.mirror, "mirror left-right (rear projection)");
      v.angle_deg("max_eye_turn_deg", c.output.eyes.max_eye_turn_rad, 1.0, 90.0,
                  "gaze beyond this is clamped (paper Table 1: ±90°)");
      v.number("blink_rate_hz", c.output.eyes.blink_rate_hz, 0.2, 5.0, "Hz",
               "blinks per second while blinking (paper: 1/s)");
      v.number("blink_duration_s", c.output.eyes.blink_duration_s, 0.1, 60.0, "s",
               "length of a BLINK action (paper: about 3 s)");
    });
    v.section("speech", "the reference term (RT) through espeak-ng", [&] {
      v.text("text", c.output.speech.text, "what RT says (paper: \"excuse me\")");
      v.text("voice", c.output.speech.voice, "espeak-ng voice, e.g. en-us, en-gb, ja");
      v.integer("rate_wpm", c.output.speech.rate_wpm, 80, 450, "speaking rate (words/min)");
      v.boolean("playback", c.output.speech.playback,
                "also play to the sound device (a WAV is always written)");
      v.text("device", c.output.speech.device, "ALSA PCM used for playback");
    });
  });
  v.section("srm", "situation recognition (SRM, paper §4.2)", [&] {
    v.angle_deg("cfov_alpha_max_deg", c.srm.cfov_alpha_max_rad, 0.0, 90.0,
                "CFOV when |alpha| is at most this (deg)");
    v.angle_deg("npfov_alpha_max_deg", c.srm.npfov_alpha_max_rad, 0.0, 180.0,
                "NPFOV when |alpha| is at most this (deg)");
    v.angle_deg("fpfov_alpha_max_deg", c.srm.fpfov_alpha_max_rad, 0.0, 180.0,
                "FPFOV when |alpha| is at most this (deg)");
    v.angle_deg("beta_max_deg", c.srm.beta_max_rad, 0.0, 90.0,
                "|beta| (pitch off the robot) allowed for CFOV, NPFOV, FPFOV (deg)");
    v.angle_deg("ofov_theta_min_deg", c.srm.ofov_theta_min_rad, 0.0, 180.0,
                "OFOV when the body is turned away from the robot beyond this (deg)");
    v.integer("debounce_frames", c.srm.debounce_frames, 1, 3000,
              "frames a situation must persist before it is recognised (paper: 30)");
    v.number("head_timeout_s", c.srm.head_timeout_s, 0.01, 60.0, "s",
             "a head observation older than this counts as not visible");
    v.number("body_timeout_s", c.srm.body_timeout_s, 0.01, 60.0, "s",
             "a body estimate older than this counts as absent");
  });
  v.section("behaviour", "the eye-contact state machine (ECM, paper §4.3, §6.4)", [&] {
    v.text("methods_file", c.behaviour.methods_file,
           "YAML file of extra or changed methods; none = the built-in M1-M4");
    v.number("response_wait_s", c.behaviour.response_wait_s, 0.1, 60.0, "s",
             "wait for a gaze crossing after each action (paper: about 4 s)");
    v.number("action_timeout_s", c.behaviour.action_timeout_s, 0.1, 60.0, "s",
             "an action without completion feedback ends after this");
    v.angle_deg("ht_speed_deg_s", c.behaviour.ht_speed_rad_s, 1.0, 300.0,
                "head turn speed (paper: 120 deg/s)");
    v.angle_deg("hs_amplitude_deg", c.behaviour.hs_amplitude_rad, 1.0, 90.0,
                "head shake amplitude either side (paper: 30 deg)");
    v.angle_deg("hs_speed_deg_s", c.behaviour.hs_speed_rad_s, 1.0, 300.0,
                "head shake speed (paper: 240 deg/s)");
    v.angle_deg("away_speed_deg_s", c.behaviour.away_speed_rad_s, 1.0, 300.0,
                "speed of the turn away after an episode (deg/s)");
    v.angle_deg("rest_pan_deg", c.behaviour.rest_pan_rad, -159.0, 159.0,
                "the rest direction, pan relative to frames.robot_head (deg)");
    v.angle_deg("arrive_tolerance_deg", c.behaviour.arrive_tolerance_rad, 0.01, 20.0,
                "a head motion's waypoint counts as reached within this (deg)");
    v.number("gaze_end_timeout_s", c.behaviour.gaze_end_timeout_s, 0.1, 600.0, "s",
             "the episode record waits at most this for the gaze to end");
    v.number("fault_settle_s", c.behaviour.fault_settle_s, 0.0, 60.0, "s",
             "after a device fault has cleared, the FSM and the head hold this long");
  });
  v.section("sim", "simulation (--sim) only", [&] {
    v.integer("seed", c.sim.seed, std::uint64_t{0}, std::uint64_t{std::numeric_limits<std::int64_t>::max()},
              "random seed: the same seed gives the same session");
    v.choice("situation", c.sim.situation, kScriptedSituations,
             "painting group the virtual participant attends to");
    v.choice("camera", c.sim.camera, kSimCameras,
             "the simulated cameras: model (pose-level) or rendered (the participant's head drawn "
             "each frame; the real HDTM and FDM run on the images)");
    pose2(v, "person", c.sim.person,
          "the participant's seat: position and the direction the seated person faces");
    pose2(v, "static_head", c.sim.static_head, "the static robot head (SR, paper §6.2)");
    v.number("room_depth_m", c.sim.room_depth_m, 1.0, 20.0, "m", "emulated room, along x");
    v.number("room_width_m", c.sim.room_width_m, 1.0, 20.0, "m", "emulated room, along y");
    v.number("homing_s", c.sim.homing_s, 0.0, 60.0, "s", "PTU emulator power-up homing time");
    v.choice("ptu_step_mode", c.sim.ptu_full_step, kPtuStepModes,
             "step mode of the emulated PTU-D46-17 (full: up to 298 deg/s; half: 149 deg/s)");
    v.angle_deg("ptu_accel_deg_s2", c.sim.ptu_accel_rad_s2, 1.0, 100000.0,
                "the emulated PTU's acceleration at power-up (its saved PA/TA, deg/s^2)");
    v.section("paintings", "P1-P7 on an arc around the seat (paper §6.2)", [&] {
      SimPaintingsConfig& pc = c.sim.paintings;
      v.number("distance_m", pc.distance_m, 0.5, 10.0, "m", "from the participant's head");
      v.number("height_m", pc.height_m, 0.5, 3.0, "m", "centre height of the paintings");
      static constexpr std::array<const char*, SimPaintingsConfig::kCount> kKeys{
          "p1_deg", "p2_deg", "p3_deg", "p4_deg", "p5_deg", "p6_deg", "p7_deg"};
      for (std::size_t i = 0; i < kKeys.size(); ++i)
        v.angle_deg(kKeys[i], pc.bearing_rad[i], -180.0, 180.0,
                    "bearing from the seat, CCW from the seat's facing (the person's left > 0)");
    });
    v.section("participant", "the virtual participant (docs/simulation.md)", [&] {
      SimParticipantConfig& pc = c.sim.participant;
      v.number("eye_height_m", pc.eye_height_m, 0.5, 2.5, "m", "seated eye height");
      v.angle_deg("head_turn_max_deg", pc.head_turn_max_rad, 0.0, 120.0,
                  "head turn relative to the body; the body turns for targets beyond");
      v.angle_deg("head_speed_deg_s", pc.head_speed_rad_s, 10.0, 1000.0, "head turn rate (deg/s)");
      v.angle_deg("body_speed_deg_s", pc.body_speed_rad_s, 5.0, 720.0, "body turn rate (deg/s)");
      v.number("dwell_mean_s", pc.dwell_mean_s, 0.1, 600.0, "s", "time on one painting: mean");
      v.number("dwell_sd_s", pc.dwell_sd_s, 0.0, 600.0, "s", "… standard deviation");
      v.number("dwell_min_s", pc.dwell_min_s, 0.0, 600.0, "s", "… shortest");
      v.number("latency_mean_s", pc.latency_mean_s, 0.0, 10.0, "s",
               "action onset to the start of the turn toward the robot: mean");
      v.number("latency_sd_s", pc.latency_sd_s, 0.0, 10.0, "s", "… standard deviation");
      v.number("latency_min_s", pc.latency_min_s, 0.0, 10.0, "s", "… shortest");
      v.number("latency_max_s", pc.latency_max_s, 0.0, 10.0, "s", "… longest");
      v.number("gaze_mean_s", pc.gaze_mean_s, 0.05, 60.0, "s",
               "gaze at the robot without a blink: mean (paper Table 3, M3)");
      v.number("gaze_sd_s", pc.gaze_sd_s, 0.0, 60.0, "s", "… standard deviation");
      v.number("gaze_blink_mean_s", pc.gaze_blink_mean_s, 0.05, 60.0, "s",
               "gaze when the robot blinks during it: mean (Table 3, M4)");
      v.number("gaze_blink_sd_s", pc.gaze_blink_sd_s, 0.0, 60.0, "s", "… standard deviation");
    });
    v.section("response", "p(response | action, situation), each given the earlier failed", [&] {
      static constexpr std::array<std::array<const char*, 4>, 4> kKeys{{
          {"ht_cfov", "ht_npfov", "ht_fpfov", "ht_ofov"},
          {"hs_cfov", "hs_npfov", "hs_fpfov", "hs_ofov"},
          {"rt_cfov", "rt_npfov", "rt_fpfov", "rt_ofov"},
          {"blink_cfov", "blink_npfov", "blink_fpfov", "blink_ofov"}}};
      for (std::size_t a = 0; a < kKeys.size(); ++a)
        for (std::size_t s = 0; s < kKeys[a].size(); ++s)
          v.number(kKeys[a][s], c.sim.response.probability[a][s], 0.0, 1.0, "",
                   "probability of a response");
    });
    v.section("head_tracker", "the simulated head tracker (paper Table 1)", [&] {
      SimHeadTrackerConfig& hc = c.sim.head_tracker;
      v.angle_deg("noise_deg", hc.noise_rad, 0.0, 45.0, "sigma of the yaw, pitch, roll errors");
      v.number("noise_correlation_s", hc.noise_correlation_s, 0.0, 60.0, "s",
               "correlation time of the errors (0 = white)");
      v.number("position_noise_m", hc.position_noise_m, 0.0, 1.0, "m",
               "sigma of the position errors");
      v.angle_deg("lost_beyond_deg", hc.lost_beyond_rad, 1.0, 180.0,
                  "|yaw| relative to the camera beyond which the head is lost");
    });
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
  Config c = parse_config(text.str(), path);
  // Relative model paths in a file are relative to that file first (resolve_model_path).
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  if (!ec) c.vision.models.config_dir = dir.lexically_normal().string();
  return c;
}

std::string emit_config(const Config& config) {
  Config copy = config;  // describe() takes non-const references; the writer only reads them
  Writer w;
  describe(w, copy);
  return w.finish();
}

}  // namespace eyecontact
