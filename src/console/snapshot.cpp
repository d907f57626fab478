#include "eyecontact/console/snapshot.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/device_health.hpp"

namespace eyecontact::console {

namespace {

using nlohmann::json;

// Fixed decimals keep the texts short (and a non-finite number becomes null).
json num(double v, double scale = 1000.0) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * scale) / scale;
}
json deg(double rad) { return num(rad_to_deg(rad), 100.0); }

json pose_json(const Pose2& p) {
  return json{{"x_m", num(p.x_m)}, {"y_m", num(p.y_m)}, {"yaw_deg", deg(p.yaw_rad)}};
}

constexpr std::array<const char*, 4> kDeviceNames{"laser", "ptu", "camera", "fdm"};

}  // namespace

void scan_to_console_points(const LaserScan& scan, const LaserGeometry& g,
                            ConsolePoints& out) {
  out.count = 0;
  const std::size_t n = scan.count;
  const std::size_t stride = n / ConsolePoints::kMax + 1;
  for (std::size_t i = 0; i < n && out.count < ConsolePoints::kMax; i += stride) {
    const int step = static_cast<int>(scan.first_step + i);
    if (step < 0 || step >= static_cast<int>(LaserScan::kMaxSteps)) break;
    const double r = scan.ranges_mm[i] / 1000.0;
    if (r < g.min_range_m() || r > g.max_range_m()) continue;  // error codes, nothing seen
    out.x_m[out.count] = static_cast<float>(g.pose().x_m + r * g.dir_x(step));
    out.y_m[out.count] = static_cast<float>(g.pose().y_m + r * g.dir_y(step));
    ++out.count;
  }
}

ConsoleScene scene_from_config(const Config& c, bool simulated, std::string session,
                               std::string condition) {
  ConsoleScene s;
  s.sim = simulated;
  s.session = std::move(session);
  s.condition = std::move(condition);
  s.laser = c.frames.laser;
  s.robot_head = c.frames.robot_head;
  s.cfov_rad = c.srm.cfov_alpha_max_rad;
  s.npfov_rad = c.srm.npfov_alpha_max_rad;
  s.fpfov_rad = c.srm.fpfov_alpha_max_rad;
  if (simulated) {
    s.room_depth_m = c.sim.room_depth_m;
    s.room_width_m = c.sim.room_width_m;
    s.participant_x_m = c.sim.person.x_m;
    s.participant_y_m = c.sim.person.y_m;
    s.have_paintings = true;
    for (std::size_t i = 0; i < SimPaintingsConfig::kCount; ++i) {
      const double yaw = c.sim.person.yaw_rad + c.sim.paintings.bearing_rad[i];
      s.paintings[i] = Pose2{c.sim.person.x_m + c.sim.paintings.distance_m * std::cos(yaw),
                             c.sim.person.y_m + c.sim.paintings.distance_m * std::sin(yaw), yaw};
    }
  }
  return s;
}

std::string scene_json(const ConsoleScene& s) {
  json j{{"type", "scene"},
         {"sim", s.sim},
         {"session", s.session},
         {"condition", s.condition},
         {"laser", pose_json(s.laser)},
         {"robot_head", pose_json(s.robot_head)},
         {"fov_deg", {{"cfov", deg(s.cfov_rad)}, {"npfov", deg(s.npfov_rad)},
                      {"fpfov", deg(s.fpfov_rad)}}}};
  if (s.room_depth_m > 0.0) {
    j["room"] = {{"depth_m", num(s.room_depth_m)}, {"width_m", num(s.room_width_m)}};
    j["seat"] = {{"x_m", num(s.participant_x_m)}, {"y_m", num(s.participant_y_m)}};
  } else {
    j["room"] = nullptr;
    j["seat"] = nullptr;
  }
  json paintings = json::array();
  if (s.have_paintings)
    for (std::size_t i = 0; i < s.paintings.size(); ++i)
      paintings.push_back({{"name", "P" + std::to_string(i + 1)},
                           {"x_m", num(s.paintings[i].x_m)},
                           {"y_m", num(s.paintings[i].y_m)}});
  j["paintings"] = std::move(paintings);
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string snapshot_json(const ConsoleSnapshot& s, const ConsolePoints* points) {
  json j{{"type", "snapshot"}, {"t_s", num(s.t_s)}, {"tick", s.tick}, {"sim", s.sim}};
  if (s.have_situation) {
    j["situation"] = {{"situation", to_string(s.situation.recognised)},
                      {"raw", to_string(s.situation.raw)},
                      {"alpha_deg", deg(s.situation.alpha_rad)},
                      {"beta_deg", deg(s.situation.beta_rad)},
                      {"theta_deg", deg(s.situation.theta_rad)}};
  } else {
    j["situation"] = {{"situation", "UNKNOWN"}, {"raw", "UNKNOWN"}, {"alpha_deg", nullptr},
                      {"beta_deg", nullptr}, {"theta_deg", nullptr}};
  }
  j["fsm"] = {{"state", std::string(s.fsm_state.view())}, {"holding", s.holding}};
  if (s.action_running) {
    j["action"] = {{"action", std::string(s.action.view())},
                   {"seq", s.action_seq},
                   {"since_s", num(s.action_since_s)}};
  } else {
    j["action"] = nullptr;
  }
  j["episode"] = {{"started", s.episode_started},
                  {"outcome", s.episode_outcome.len ? json(std::string(s.episode_outcome.view()))
                                                    : json(nullptr)}};
  json bodies = json::array();
  if (s.have_bodies)
    for (std::size_t i = 0; i < s.bodies.count && i < BodySet::kMaxBodies; ++i) {
      const BodyEstimate& b = s.bodies.bodies[i];
      bodies.push_back({{"id", b.id},
                        {"x_m", num(b.pose.x_m)},
                        {"y_m", num(b.pose.y_m)},
                        {"theta_deg", deg(b.pose.yaw_rad)},
                        {"distance_m", num(b.distance_m)},
                        {"confidence", num(b.confidence)},
                        {"target", i == 0}});
    }
  j["bodies"] = std::move(bodies);
  if (s.have_head && s.head.visible) {
    j["head"] = {{"visible", true},
                 {"x_m", num(s.head.x_m)},
                 {"y_m", num(s.head.y_m)},
                 {"z_m", num(s.head.z_m)},
                 {"yaw_deg", deg(s.head.yaw_rad)},
                 {"pitch_deg", deg(s.head.pitch_rad)},
                 {"roll_deg", deg(s.head.roll_rad)},
                 {"confidence", num(s.head.confidence)}};
  } else {
    j["head"] = {{"visible", false}};
  }
  if (s.have_ptu && s.ptu.connected) {
    j["ptu"] = {{"connected", true},
                {"pan_deg", deg(s.ptu.pan_rad)},
                {"tilt_deg", deg(s.ptu.tilt_rad)},
                {"moving", s.ptu.moving}};
  } else {
    j["ptu"] = {{"connected", false}};
  }
  j["gaze"] = s.have_gaze ? json{{"crossing", s.gaze_crossing}} : json(nullptr);
  j["loop"] = {{"ticks", s.ticks},
               {"overruns", s.overruns},
               {"missed_ticks", s.missed_ticks},
               {"period_mean_ms", num(s.period_mean_ms)},
               {"period_max_ms", num(s.period_max_ms)},
               {"period_p99_ms", num(s.period_p99_ms)},
               {"cost_mean_ms", num(s.cost_mean_ms, 10000.0)},
               {"cost_max_ms", num(s.cost_max_ms, 10000.0)},
               {"records_lost", s.records_lost}};
  json devices = json::object();
  for (std::size_t i = 0; i < s.devices.size(); ++i) {
    const ConsoleDevice& d = s.devices[i];
    if (!d.watched) {
      devices[kDeviceNames[i]] = nullptr;
      continue;
    }
    devices[kDeviceNames[i]] = {
        {"up", d.up},
        {"last_fault", std::string(to_string(static_cast<DeviceFault>(d.last_fault)))},
        {"downs", d.downs},
        {"garbage", d.garbage}};
  }
  j["devices"] = std::move(devices);
  j["faults"] = s.faults;
  json xs = json::array(), ys = json::array();
  if (points != nullptr)
    for (std::size_t i = 0; i < points->count && i < ConsolePoints::kMax; ++i) {
      xs.push_back(num(points->x_m[i], 100.0));
      ys.push_back(num(points->y_m[i], 100.0));
    }
  j["points"] = {{"x_m", std::move(xs)}, {"y_m", std::move(ys)}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace eyecontact::console
