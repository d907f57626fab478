#include "eyecontact/ros2/messages.hpp"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact::ros2 {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kNsPerS = 1'000'000'000LL;

double number_or_nan(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}
double deg_or_nan(const nlohmann::json& j, const char* key) {
  const double d = number_or_nan(j, key);
  return std::isnan(d) ? kNaN : deg_to_rad(d);
}
std::string text_or_empty(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string{};
}

Quaternion yaw_only(double yaw_rad) { return quaternion_from_ypr(yaw_rad, 0.0, 0.0); }

TransformStamped transform(const Time& stamp, std::string_view parent, std::string_view child,
                           Vector3 t, Quaternion q) {
  TransformStamped ts;
  ts.header.stamp = stamp;
  ts.header.frame_id = std::string(parent);
  ts.child_frame_id = std::string(child);
  ts.translation = t;
  ts.rotation = q;
  return ts;
}

}  // namespace

std::string dds_topic(std::string_view name_space, std::string_view name) {
  std::string t = "rt";
  if (name_space != "/") t += name_space;
  t += '/';
  t += name;
  return t;
}

Time to_time(Nanos wall) {
  std::int64_t ns = wall.count();
  if (ns < 0) return Time{};
  constexpr std::int64_t kMax =
      static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::max()) * kNsPerS + (kNsPerS - 1);
  if (ns > kMax) ns = kMax;
  return Time{static_cast<std::int32_t>(ns / kNsPerS), static_cast<std::uint32_t>(ns % kNsPerS)};
}

Nanos from_time(const Time& t) {
  return Nanos{static_cast<std::int64_t>(t.sec) * kNsPerS + static_cast<std::int64_t>(t.nanosec)};
}

StampMap make_stamp_map(Nanos origin, Nanos session_now, Nanos wall_now) {
  return StampMap{origin, wall_now - session_now};
}

Quaternion quaternion_from_ypr(double yaw_rad, double pitch_up_rad, double roll_rad) {
  // ROS's pitch (about y) is positive nose-down: eyecontact's "up" is its negative.
  const double pitch = -pitch_up_rad;
  const double cy = std::cos(yaw_rad / 2), sy = std::sin(yaw_rad / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cr = std::cos(roll_rad / 2), sr = std::sin(roll_rad / 2);
  Quaternion q;
  q.w = cr * cp * cy + sr * sp * sy;
  q.x = sr * cp * cy - cr * sp * sy;
  q.y = cr * sp * cy + sr * cp * sy;
  q.z = cr * cp * sy - sr * sp * cy;
  return q;
}

void ypr_from_quaternion(const Quaternion& qin, double& yaw_rad, double& pitch_up_rad,
                         double& roll_rad) {
  const double n = std::sqrt(qin.w * qin.w + qin.x * qin.x + qin.y * qin.y + qin.z * qin.z);
  const Quaternion q = n > 0 ? Quaternion{qin.x / n, qin.y / n, qin.z / n, qin.w / n} : Quaternion{};
  roll_rad = std::atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y));
  const double s = std::clamp(2 * (q.w * q.y - q.z * q.x), -1.0, 1.0);
  pitch_up_rad = -std::asin(s);
  yaw_rad = std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

void encode_scan(const LaserScan& scan, const ScanGeometry& g, const StampMap& stamps,
                 LaserScanMsg& out) {
  const double step_rad = 2.0 * kPi / g.steps_per_rev;
  const std::size_t count = std::min<std::size_t>(scan.count, LaserScan::kMaxSteps);
  out.header.stamp = stamps.of_session(scan.stamp);
  if (out.header.frame_id != kLaserFrame) out.header.frame_id = std::string(kLaserFrame);
  out.angle_min = static_cast<float>((scan.first_step - g.front_step) * step_rad);
  const int last = scan.first_step + static_cast<int>(count == 0 ? 0 : count - 1);
  out.angle_max = static_cast<float>((last - g.front_step) * step_rad);
  out.angle_increment = static_cast<float>(step_rad);
  out.scan_time = static_cast<float>(g.scan_time_s);
  out.time_increment = static_cast<float>(g.scan_time_s / g.steps_per_rev);
  out.range_min = static_cast<float>(g.min_range_m);
  out.range_max = static_cast<float>(g.max_range_m);
  out.ranges.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint16_t mm = scan.ranges_mm[i];
    out.ranges[i] = mm < 20 ? std::numeric_limits<float>::quiet_NaN()
                            : static_cast<float>(mm) * 0.001F;
  }
}

std::vector<TransformStamped> frames_tf(const FramesConfig& f, double camera_pitch_rad,
                                        double pan_rad, double tilt_rad, const Time& stamp) {
  std::vector<TransformStamped> v;
  v.reserve(5);
  v.push_back(transform(stamp, kRoomFrame, kLaserFrame,
                        {f.laser.x_m, f.laser.y_m, f.laser_height_m}, yaw_only(f.laser.yaw_rad)));
  v.push_back(transform(stamp, kRoomFrame, kCameraFrame,
                        {f.camera.x_m, f.camera.y_m, f.camera_height_m},
                        quaternion_from_ypr(f.camera.yaw_rad, camera_pitch_rad, 0.0)));
  v.push_back(transform(stamp, kRoomFrame, kHeadBaseFrame,
                        {f.robot_head.x_m, f.robot_head.y_m, f.robot_head_height_m},
                        yaw_only(f.robot_head.yaw_rad)));
  v.push_back(transform(stamp, kHeadBaseFrame, kHeadPanFrame, {}, yaw_only(pan_rad)));
  v.push_back(transform(stamp, kHeadPanFrame, kHeadTiltFrame, {},
                        quaternion_from_ypr(0.0, tilt_rad, 0.0)));
  return v;
}

RecordMessage encode_record(std::string_view line, const StampMap& stamps, double laser_height_m) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return {};
  const auto type_it = j.find("type");
  const auto t_it = j.find("t");
  if (type_it == j.end() || !type_it->is_string() || t_it == j.end() || !t_it->is_number())
    return {};
  const std::string& type = type_it->get_ref<const std::string&>();
  const double t_s = t_it->get<double>();
  Header h;
  h.stamp = stamps.of_record_t(t_s);
  h.frame_id = std::string(kRoomFrame);
  if (type == "body") {
    BodyMsg m;
    m.header = std::move(h);
    m.id = j.value("id", 0U);
    m.theta_rad = deg_or_nan(j, "theta_deg");
    m.pose.position = {number_or_nan(j, "x"), number_or_nan(j, "y"), laser_height_m};
    m.pose.orientation = yaw_only(std::isnan(m.theta_rad) ? 0.0 : m.theta_rad);
    m.distance_m = number_or_nan(j, "distance");
    m.confidence = number_or_nan(j, "confidence");
    m.target = j.value("target", false);
    return m;
  }
  if (type == "head") {
    HeadPoseMsg m;
    m.header = std::move(h);
    m.visible = j.value("visible", false);
    m.confidence = number_or_nan(j, "confidence");
    if (m.visible) {
      m.yaw_rad = deg_or_nan(j, "yaw_deg");
      m.pitch_rad = deg_or_nan(j, "pitch_deg");
      m.roll_rad = deg_or_nan(j, "roll_deg");
      m.pose.position = {number_or_nan(j, "x"), number_or_nan(j, "y"), number_or_nan(j, "z")};
      m.pose.orientation = quaternion_from_ypr(m.yaw_rad, m.pitch_rad, m.roll_rad);
    }
    return m;
  }
  if (type == "situation") {
    SituationMsg m;
    m.header = std::move(h);
    m.situation = text_or_empty(j, "situation");
    m.alpha_rad = deg_or_nan(j, "alpha_deg");
    m.beta_rad = deg_or_nan(j, "beta_deg");
    m.theta_rad = deg_or_nan(j, "theta_deg");
    return m;
  }
  if (type == "state") {
    StateMsg m;
    m.header = std::move(h);
    m.from_state = text_or_empty(j, "from");
    m.to_state = text_or_empty(j, "to");
    return m;
  }
  if (type == "action") {
    ActionMsg m;
    m.header = std::move(h);
    m.seq = j.value("seq", 0U);
    m.action = text_or_empty(j, "action");
    m.phase = text_or_empty(j, "phase");
    return m;
  }
  if (type == "episode") {
    EpisodeMsg m;
    m.header = std::move(h);
    m.outcome = text_or_empty(j, "outcome");
    m.method = text_or_empty(j, "method");
    m.situation = text_or_empty(j, "situation");
    if (const auto a = j.find("actions"); a != j.end() && a->is_array())
      for (const auto& e : *a)
        if (e.is_string()) m.actions.push_back(e.get<std::string>());
    m.response_action = text_or_empty(j, "response_action");
    m.response_latency_s = number_or_nan(j, "response_latency_s");
    m.gaze_time_s = number_or_nan(j, "gaze_time_s");
    m.gaze_censored = j.value("gaze_censored", false);
    return m;
  }
  if (type == "ptu") {
    const double pan = deg_or_nan(j, "pan_deg"), tilt = deg_or_nan(j, "tilt_deg");
    if (std::isnan(pan) || std::isnan(tilt)) return {};
    return PtuPosition{t_s, pan, tilt};
  }
  return {};
}

std::optional<OperatorOverride> parse_override(std::string_view action) {
  if (action == "next") return OperatorOverride::kForceNext;
  if (action == "abort") return OperatorOverride::kAbort;
  return std::nullopt;
}

std::optional<HeadObservation> head_from_pose(const PoseStampedMsg& msg, const StampMap& stamps,
                                              std::string* why) {
  if (msg.header.frame_id != kRoomFrame) {
    if (why) *why = "frame_id '" + msg.header.frame_id + "' is not '" + std::string(kRoomFrame) + "'";
    return std::nullopt;
  }
  const Pose& p = msg.pose;
  const double values[] = {p.position.x, p.position.y, p.position.z, p.orientation.x,
                           p.orientation.y, p.orientation.z, p.orientation.w};
  for (double v : values)
    if (!std::isfinite(v)) {
      if (why) *why = "the pose is not finite";
      return std::nullopt;
    }
  const Quaternion& q = p.orientation;
  if (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w < 1e-12) {
    if (why) *why = "the orientation is a zero quaternion";
    return std::nullopt;
  }
  HeadObservation h;
  h.stamp = stamps.session_of(msg.header.stamp);
  h.visible = true;
  h.x_m = p.position.x;
  h.y_m = p.position.y;
  h.z_m = p.position.z;
  ypr_from_quaternion(q, h.yaw_rad, h.pitch_rad, h.roll_rad);
  h.confidence = 1.0;
  return h;
}

}  // namespace eyecontact::ros2
