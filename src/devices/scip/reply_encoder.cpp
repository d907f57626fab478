#include "eyecontact/devices/scip/reply_encoder.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace eyecontact::scip {

void append_echo(std::string& out, std::string_view echo) {
  out += echo;
  out += '\n';
}

void append_status(std::string& out, const Status& status) {
  out += status.text();
  if (!status.one_char) out += sum(status.text());  // 1-char statuses carry no sum (A2)
  out += '\n';
}

void append_data_line(std::string& out, std::string_view payload) {
  out += payload;
  out += sum(payload);
  out += '\n';
}

void append_info_line(std::string& out, std::string_view label, std::string_view value) {
  const std::size_t begin = out.size();
  out += label;
  out += ':';
  out += value;
  const char s = sum(std::string_view(out).substr(begin));  // "LABEL:value", no ';' (A2)
  out += ';';
  out += s;
  out += '\n';
}

void append_simple_reply(std::string& out, std::string_view echo, const Status& status) {
  append_echo(out, echo);
  append_status(out, status);
  out += '\n';
}

std::string scan_block_echo(std::string_view request_echo, int remaining) {
  std::string e(request_echo);
  const std::size_t semi = e.find(';');
  const std::size_t body = semi == std::string::npos ? e.size() : semi;
  if (body < 2 || remaining < 0 || remaining > 99) return e;
  // The count field is the last two digits of the fields (A7).
  e[body - 2] = static_cast<char>('0' + remaining / 10);
  e[body - 1] = static_cast<char>('0' + remaining % 10);
  return e;
}

namespace {
// Every value as W characters (A4), saturated as encode() does.
template <std::size_t W>
void encode_all(std::span<const std::uint16_t> values, char* out) {
  constexpr std::uint32_t kMax = max_encodable(static_cast<int>(W));
  for (std::uint16_t value : values) {
    const std::uint32_t v = std::min<std::uint32_t>(value, kMax);
    for (std::size_t i = 0; i < W; ++i)
      *out++ = static_cast<char>(((v >> (6 * (W - 1 - i))) & kSixBitMask) + 0x30u);
  }
}
}  // namespace

void append_scan_reply(std::string& out, std::string_view echo, const Status& status,
                       std::uint32_t timestamp_ms, std::span<const std::uint16_t> values,
                       int width) {
  append_echo(out, echo);
  append_status(out, status);
  char ts[4];
  encode(timestamp_ms, 4, ts);
  append_data_line(out, std::string_view(ts, 4));
  // The data lines, written in place: every value's characters first, then cut into lines of 64
  // with their sums (DataLineWriter's layout, a character at a time there, a line at a time here).
  const std::size_t w = static_cast<std::size_t>(std::clamp(width, 1, 5));
  const std::size_t chars = values.size() * w;
  const std::size_t lines = (chars + kDataLineChars - 1) / kDataLineChars;
  const std::size_t at = out.size();
  out.resize(at + chars + 2 * lines + 1);
  char* const base = out.data() + at;
  // The characters go to the end of the new space, and the lines are moved down over them, so
  // no scratch buffer is needed: line k's start (k·66) never passes line k's characters (2·lines
  // + k·64 from the start).
  char* const chars_at = base + 2 * lines;
  switch (w) {
    case 2: encode_all<2>(values, chars_at); break;
    case 3: encode_all<3>(values, chars_at); break;
    default:
      for (std::size_t i = 0; i < values.size(); ++i)
        encode(values[i], static_cast<int>(w), chars_at + i * w);
  }
  char* dst = base;
  for (std::size_t k = 0; k < lines; ++k) {
    const std::size_t n = std::min(kDataLineChars, chars - k * kDataLineChars);
    const char* src = chars_at + k * kDataLineChars;
    std::uint32_t line_sum = 0;
    for (std::size_t i = 0; i < n; ++i) line_sum += static_cast<unsigned char>(src[i]);
    std::memmove(dst, src, n);
    dst += n;
    *dst++ = static_cast<char>((line_sum & kSixBitMask) + 0x30u);
    *dst++ = '\n';
  }
  *dst = '\n';
}

std::size_t cluster_ranges(std::span<const std::uint16_t> ranges_by_step, const ScanParams& p,
                           std::uint16_t dmin_mm, std::span<std::uint16_t> out) {
  const int cluster = p.cluster == 0 ? 1 : p.cluster;
  const int last = std::min<int>(p.end, static_cast<int>(ranges_by_step.size()) - 1);
  if (cluster == 1) {  // every step its own value: a copy
    if (p.start > last) return 0;
    const std::size_t n = std::min(out.size(), static_cast<std::size_t>(last - p.start + 1));
    std::copy_n(ranges_by_step.begin() + p.start, n, out.begin());
    return n;
  }
  std::size_t n = 0;
  for (int s = p.start; s <= last && n < out.size(); s += cluster) {
    std::uint16_t best_valid = std::numeric_limits<std::uint16_t>::max();
    std::uint16_t best_error = std::numeric_limits<std::uint16_t>::max();
    bool any_valid = false;
    for (int k = s; k < s + cluster && k <= last; ++k) {
      const std::uint16_t r = ranges_by_step[static_cast<std::size_t>(k)];
      if (r >= dmin_mm) {
        any_valid = true;
        best_valid = std::min(best_valid, r);
      } else {
        best_error = std::min(best_error, r);
      }
    }
    out[n++] = any_valid ? best_valid : best_error;
  }
  return n;
}

void append_vv_reply(std::string& out, std::string_view echo, const UrgIdentity& id) {
  append_echo(out, echo);
  append_status(out, kStatusOk);
  append_info_line(out, "VEND", id.vendor);
  append_info_line(out, "PROD", id.product);
  append_info_line(out, "FIRM", id.firmware);
  append_info_line(out, "PROT", id.protocol);
  append_info_line(out, "SERI", id.serial);
  out += '\n';
}

void append_pp_reply(std::string& out, std::string_view echo, const UrgIdentity& id) {
  append_echo(out, echo);
  append_status(out, kStatusOk);
  // Values of the URG-04LX (A6, A8).
  append_info_line(out, "MODL", id.model);
  append_info_line(out, "DMIN", std::to_string(kUrg04lxDminMm));
  append_info_line(out, "DMAX", std::to_string(kUrg04lxDmaxMm));
  append_info_line(out, "ARES", std::to_string(kUrg04lxStepsPerRev));
  append_info_line(out, "AMIN", std::to_string(kUrg04lxFirstMeasuredStep));
  append_info_line(out, "AMAX", std::to_string(kUrg04lxLastMeasuredStep));
  append_info_line(out, "AFRT", std::to_string(kUrg04lxFrontStep));
  append_info_line(out, "SCAN", std::to_string(kUrg04lxScanRpm));
  out += '\n';
}

void append_ii_reply(std::string& out, std::string_view echo, const UrgIdentity& id,
                     const UrgStateText& state) {
  append_echo(out, echo);
  append_status(out, kStatusOk);
  append_info_line(out, "MODL", id.model);
  append_info_line(out, "LASR", state.laser_on ? "ON" : "OFF");
  append_info_line(out, "SCSP", state.motor_speed);
  append_info_line(out, "MESM", state.measurement_mode);
  append_info_line(out, "SBPS", state.bit_rate);
  append_info_line(out, "TIME", state.time);
  append_info_line(out, "STAT", state.status);
  out += '\n';
}

}  // namespace eyecontact::scip
