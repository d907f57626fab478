#include "eyecontact/core/record.hpp"

#include "eyecontact/core/fixed_format.hpp"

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

void Record::put_double(double v, int decimals) {
  if (!std::isfinite(v)) {
    put("null");
    return;
  }
  // Trailing zeros trimmed ("1.5000" -> "1.5", "2.0000" -> "2") to keep lines short.
  char tmp[64];
  put(std::string_view(tmp, format_fixed(v, decimals, tmp, sizeof tmp, /*trim=*/true)));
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
