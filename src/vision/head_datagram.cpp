#include "eyecontact/vision/head_datagram.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "eyecontact/core/fixed_format.hpp"

namespace eyecontact::vision {

std::string_view to_string(DatagramError e) {
  switch (e) {
    case DatagramError::kNone: return "ok";
    case DatagramError::kEmpty: return "empty datagram";
    case DatagramError::kTooLong: return "longer than 256 bytes";
    case DatagramError::kNotText: return "not one line of printable ASCII";
    case DatagramError::kFieldCount: return "not twelve fields separated by single spaces";
    case DatagramError::kBadMagic: return "does not start with ECHEAD";
    case DatagramError::kBadVersion: return "unknown format version (expected 1)";
    case DatagramError::kBadSeq: return "seq is not an integer 0..4294967295";
    case DatagramError::kBadFrame: return "frame is not room or camera";
    case DatagramError::kBadVisible: return "visible is not 0 or 1";
    case DatagramError::kBadNumber: return "a value is not a decimal number";
    case DatagramError::kOutOfRange: return "a value is out of range";
  }
  return "?";
}

namespace {

constexpr std::size_t kFields = 12;
constexpr std::array<std::string_view, kFields> kFieldNames{
    "magic", "version", "seq", "frame", "visible", "x_m",
    "y_m",   "z_m",     "yaw_deg", "pitch_deg", "roll_deg", "confidence"};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// [-]digits[.digits][(e|E)[-|+]digits], nothing else; finite.
bool parse_number(std::string_view s, double& out) {
  std::size_t i = 0;
  if (i < s.size() && s[i] == '-') ++i;
  const std::size_t int_start = i;
  while (i < s.size() && is_digit(s[i])) ++i;
  if (i == int_start) return false;
  if (i < s.size() && s[i] == '.') {
    ++i;
    const std::size_t frac = i;
    while (i < s.size() && is_digit(s[i])) ++i;
    if (i == frac) return false;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    const std::size_t exp = i;
    while (i < s.size() && is_digit(s[i])) ++i;
    if (i == exp) return false;
  }
  if (i != s.size()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

DatagramError parse_head_datagram(std::span<const char> bytes, HeadDatagram& out,
                                  std::string_view* field) {
  const auto fail = [field](DatagramError e, std::size_t f) {
    if (field) *field = f < kFields ? kFieldNames[f] : std::string_view{};
    return e;
  };
  if (bytes.empty()) return fail(DatagramError::kEmpty, kFields);
  if (bytes.size() > kMaxHeadDatagram) return fail(DatagramError::kTooLong, kFields);
  std::string_view text(bytes.data(), bytes.size());
  if (text.back() == '\n') text.remove_suffix(1);
  for (char c : text)
    if (c < 0x20 || c > 0x7e) return fail(DatagramError::kNotText, kFields);

  std::array<std::string_view, kFields> f{};
  std::size_t n = 0, start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ' ') {
      if (i == start || n == kFields) return fail(DatagramError::kFieldCount, kFields);
      f[n++] = text.substr(start, i - start);
      start = i + 1;
    }
  }
  if (n != kFields) return fail(DatagramError::kFieldCount, kFields);
  if (f[0] != "ECHEAD") return fail(DatagramError::kBadMagic, 0);
  if (f[1] != "1") return fail(DatagramError::kBadVersion, 1);

  std::uint32_t seq = 0;
  for (char c : f[2])
    if (!is_digit(c)) return fail(DatagramError::kBadSeq, 2);
  const auto r = std::from_chars(f[2].data(), f[2].data() + f[2].size(), seq);
  if (r.ec != std::errc{} || r.ptr != f[2].data() + f[2].size())
    return fail(DatagramError::kBadSeq, 2);
  out.seq = seq;

  if (f[3] == "room") {
    out.frame = HeadFrameId::kRoom;
  } else if (f[3] == "camera") {
    out.frame = HeadFrameId::kCamera;
  } else {
    return fail(DatagramError::kBadFrame, 3);
  }
  if (f[4] != "0" && f[4] != "1") return fail(DatagramError::kBadVisible, 4);
  out.visible = f[4] == "1";

  std::array<double, 7> v{};
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!parse_number(f[5 + i], v[i])) return fail(DatagramError::kBadNumber, 5 + i);
  constexpr std::array<double, 7> kLimit{100.0, 100.0, 100.0, 180.0, 90.0, 180.0, 1.0};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double lo = i == 6 ? 0.0 : -kLimit[i];
    if (v[i] < lo || v[i] > kLimit[i]) return fail(DatagramError::kOutOfRange, 5 + i);
  }
  out.x_m = v[0];
  out.y_m = v[1];
  out.z_m = v[2];
  out.yaw_rad = deg_to_rad(v[3]);
  out.pitch_rad = deg_to_rad(v[4]);
  out.roll_rad = deg_to_rad(v[5]);
  out.confidence = v[6];
  if (field) *field = {};
  return DatagramError::kNone;
}

std::string encode_head_datagram(const HeadDatagram& d) {
  // "ECHEAD 1 seq frame visible x y z (.4f, m) yaw pitch roll (.3f, deg) confidence (.3f)\n"
  std::string out = fmt::format("ECHEAD 1 {} {} {}", d.seq,
                                d.frame == HeadFrameId::kRoom ? "room" : "camera",
                                d.visible ? 1 : 0);
  const auto add = [&out](double v, int decimals) {
    out += ' ';
    append_fixed(out, v, decimals, /*trim=*/false);
  };
  add(d.x_m, 4);
  add(d.y_m, 4);
  add(d.z_m, 4);
  add(rad_to_deg(d.yaw_rad), 3);
  add(rad_to_deg(d.pitch_rad), 3);
  add(rad_to_deg(d.roll_rad), 3);
  add(d.confidence, 3);
  out += '\n';
  return out;
}

bool HeadDatagramReceiver::on_datagram(std::span<const char> bytes, Nanos received,
                                       HeadObservation& out) {
  ++stats_.received;
  HeadDatagram d;
  last_error_ = parse_head_datagram(bytes, d);
  if (last_error_ != DatagramError::kNone) {
    ++stats_.malformed;
    ++stats_.by_error[static_cast<std::size_t>(last_error_)];
    return false;
  }
  if (have_seq_) {
    const std::uint32_t ahead = d.seq - last_seq_;   // modulo 2^32
    const std::uint32_t behind = last_seq_ - d.seq;
    if (ahead == 0 || ahead > 0x80000000u) {
      if (behind > 1000) {
        ++stats_.restarts;  // the sender started again from a low seq
      } else {
        ++stats_.out_of_order;
        return false;
      }
    }
  }
  have_seq_ = true;
  last_seq_ = d.seq;
  ++stats_.accepted;

  out = HeadObservation{};
  out.stamp = received;
  out.visible = d.visible;
  if (!d.visible) return true;
  out.confidence = d.confidence;
  Pose3 head = Pose3::from_ypr({d.x_m, d.y_m, d.z_m}, d.yaw_rad, d.pitch_rad, d.roll_rad);
  if (d.frame == HeadFrameId::kCamera) {
    // Camera-relative angles are zero facing the camera: the head's axes are turned by π about
    // the camera's z axis (see types.hpp).
    const Eigen::Matrix3d r = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).matrix() *
                              head.transform.linear();
    head.transform.linear() = r;
    head = camera_ * head;
  }
  const Eigen::Matrix3d r = head.transform.linear();
  out.x_m = head.position().x();
  out.y_m = head.position().y();
  out.z_m = head.position().z();
  out.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  out.pitch_rad = std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  out.roll_rad = std::atan2(r(2, 1), r(2, 2));
  return true;
}

}  // namespace eyecontact::vision
