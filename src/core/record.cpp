#include "eyecontact/core/record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace eyecontact {

Record::Record(double t_s, std::string_view type) {
  type_len_ = static_cast<std::uint8_t>(std::min(type.size(), type_.size()));
  std::memcpy(type_.data(), type.data(), type_len_);
  put('{');
  depth_ = 1;
  field("t", t_s, 6);
  field("type", type);
}

void Record::put(char c) {
  if (len_ + 2u >= kCapacity) {  // keep room for the closing "}\n"
    overflowed_ = true;
    return;
  }
  buf_[len_++] = c;
}

void Record::put(std::string_view s) {
  if (len_ + s.size() + 2u >= kCapacity) {
    overflowed_ = true;
    return;
  }
  std::memcpy(buf_.data() + len_, s.data(), s.size());
  len_ = static_cast<std::uint16_t>(len_ + s.size());
}

void Record::put_string(std::string_view s) {
  // Keys and most values need no escape: one copy.
  if (std::none_of(s.begin(), s.end(), [](char c) {
        return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20;
      })) {
    put('"');
    put(s);
    put('"');
    return;
  }
  put('"');
  for (char c : s) {
    switch (c) {
      case '"': put("\\\""); break;
      case '\\': put("\\\\"); break;
      case '\n': put("\\n"); break;
      case '\r': put("\\r"); break;
      case '\t': put("\\t"); break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          auto r = fmt::format_to_n(esc, sizeof esc, "\\u{:04x}", static_cast<unsigned>(c));
          put(std::string_view(esc, r.size));
        } else {
          put(c);
        }
    }
  }
  put('"');
}

void Record::separator() {
  const std::uint16_t bit = static_cast<std::uint16_t>(1u << depth_);
  if (need_comma_ & bit) put(',');
  need_comma_ = static_cast<std::uint16_t>(need_comma_ | bit);
}

void Record::put_key(std::string_view key) {
  separator();
  put_string(key);
  put(':');
}

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

// `v` with `decimals` (0..9) decimals, trailing zeros trimmed, "-0" as "0": what fmt's "{:.Nf}"
// then the trim give, by integer arithmetic, when the rounding is unambiguous — the scaled value
// below 2^40 (its rounding error under 2^-12) and its fraction not within 10^-3 of one half.
// Returns the length written, 0 when the caller must use fmt.
std::size_t fixed_fast(double v, int decimals, char* out) {
  if (decimals < 0 || decimals > 9) return 0;
  const double scaled = v * kPow10[decimals];
  if (!(std::fabs(scaled) < 1099511627776.0)) return 0;  // 2^40
  const double r = std::nearbyint(scaled);
  if (std::fabs(std::fabs(scaled - r) - 0.5) < 1e-3) return 0;
  auto n = static_cast<std::int64_t>(r);
  std::size_t len = 0;
  if (n == 0) {
    out[len++] = '0';
    return len;
  }
  if (n < 0) {
    out[len++] = '-';
    n = -n;
  }
  char digits[24];
  int count = 0;
  for (std::int64_t m = n; m > 0; m /= 10) digits[count++] = static_cast<char>('0' + m % 10);
  while (count <= decimals) digits[count++] = '0';  // a leading "0." for |v| < 1
  int first_kept = 0;  // trailing zeros of the fraction are dropped
  while (first_kept < decimals && digits[first_kept] == '0') ++first_kept;
  for (int i = count - 1; i >= decimals; --i) out[len++] = digits[i];
  if (first_kept < decimals) {
    out[len++] = '.';
    for (int i = decimals - 1; i >= first_kept; --i) out[len++] = digits[i];
  }
  return len;
}

}  // namespace

void Record::put_double(double v, int decimals) {
  if (!std::isfinite(v)) {
    put("null");
    return;
  }
  char tmp[64];
  if (const std::size_t n = fixed_fast(v, decimals, tmp); n > 0) {
    put(std::string_view(tmp, n));
    return;
  }
  auto r = fmt::format_to_n(tmp, sizeof tmp, "{:.{}f}", v, decimals);
  std::string_view s(tmp, std::min<std::size_t>(r.size, sizeof tmp));
  // Trim trailing zeros ("1.5000" -> "1.5", "2.0000" -> "2") to keep lines short.
  if (s.find('.') != std::string_view::npos) {
    while (!s.empty() && s.back() == '0') s.remove_suffix(1);
    if (!s.empty() && s.back() == '.') s.remove_suffix(1);
  }
  if (s == "-0") s = "0";
  put(s);
}

Record& Record::field(std::string_view key, double value, int decimals) {
  put_key(key);
  put_double(value, decimals);
  return *this;
}

Record& Record::field(std::string_view key, std::int64_t value) {
  put_key(key);
  char tmp[24];
  auto r = fmt::format_to_n(tmp, sizeof tmp, "{}", value);
  put(std::string_view(tmp, r.size));
  return *this;
}

Record& Record::field(std::string_view key, std::uint64_t value) {
  put_key(key);
  char tmp[24];
  auto r = fmt::format_to_n(tmp, sizeof tmp, "{}", value);
  put(std::string_view(tmp, r.size));
  return *this;
}

Record& Record::field(std::string_view key, bool value) {
  put_key(key);
  put(value ? "true" : "false");
  return *this;
}

Record& Record::field(std::string_view key, std::string_view value) {
  put_key(key);
  put_string(value);
  return *this;
}

Record& Record::null_field(std::string_view key) {
  put_key(key);
  put("null");
  return *this;
}

Record& Record::raw_field(std::string_view key, std::string_view json) {
  put_key(key);
  put(json);
  return *this;
}

Record& Record::begin_array(std::string_view key) {
  put_key(key);
  put('[');
  ++depth_;
  need_comma_ = static_cast<std::uint16_t>(need_comma_ & ~(1u << depth_));
  return *this;
}

Record& Record::element(std::string_view value) {
  separator();
  put_string(value);
  return *this;
}

Record& Record::element(double value, int decimals) {
  separator();
  put_double(value, decimals);
  return *this;
}

Record& Record::end_array() {
  put(']');
  if (depth_ > 1) --depth_;
  return *this;
}

Record& Record::begin_object(std::string_view key) {
  put_key(key);
  put('{');
  ++depth_;
  need_comma_ = static_cast<std::uint16_t>(need_comma_ & ~(1u << depth_));
  return *this;
}

Record& Record::end_object() {
  put('}');
  if (depth_ > 1) --depth_;
  return *this;
}

std::string_view Record::line() {
  if (len_ == 0) return {};
  if (!closed_) {
    // put() always leaves room for these two characters.
    buf_[len_++] = '}';
    buf_[len_++] = '\n';
    closed_ = true;
  }
  return {buf_.data(), len_};
}

}  // namespace eyecontact
