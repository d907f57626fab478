#include "eyecontact/core/fixed_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

#include <fmt/format.h>

namespace eyecontact {

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

// The integer path: the scaled value below 2^40 (so its rounding error stays under 2^-12) and
// its fraction not within 10^-3 of one half, where the rounding of the computed product is the
// rounding of the exact one. 0 when it does not apply.
std::size_t fast(double v, int decimals, char* out, bool trim) {
  if (decimals < 0 || decimals > 9) return 0;
  const double scaled = v * kPow10[decimals];
  if (!(std::fabs(scaled) < 1099511627776.0)) return 0;  // 2^40
  const double r = std::nearbyint(scaled);
  if (std::fabs(std::fabs(scaled - r) - 0.5) < 1e-3) return 0;
  auto n = static_cast<std::int64_t>(r);
  std::size_t len = 0;
  if (n == 0 && trim) {
    out[len++] = '0';
    return len;
  }
  if (std::signbit(v)) out[len++] = '-';  // fmt keeps the sign of a negative that rounds to 0
  if (n < 0) n = -n;
  char digits[24];
  int count = 0;
  for (std::int64_t m = n; m > 0; m /= 10) digits[count++] = static_cast<char>('0' + m % 10);
  while (count <= decimals) digits[count++] = '0';  // a leading "0." below 1
  int first_kept = 0;  // trim: the fraction's trailing zeros are dropped
  if (trim)
    while (first_kept < decimals && digits[first_kept] == '0') ++first_kept;
  for (int i = count - 1; i >= decimals; --i) out[len++] = digits[i];
  if (first_kept < decimals) {
    out[len++] = '.';
    for (int i = decimals - 1; i >= first_kept; --i) out[len++] = digits[i];
  }
  return len;
}

// fmt's text, trimmed in place when asked.
std::size_t trimmed(char* out, std::string_view s, bool trim) {
  if (trim) {
    if (s.find('.') != std::string_view::npos) {
      while (!s.empty() && s.back() == '0') s.remove_suffix(1);
      if (!s.empty() && s.back() == '.') s.remove_suffix(1);
    }
    if (s == "-0") {
      out[0] = '0';
      return 1;
    }
  }
  return s.size();
}

}  // namespace

// The longest text of the integer path: '-', 13 digits (below 2^40 · 10^…), '.', 9 decimals.
constexpr std::size_t kFastMax = 32;

std::size_t format_fixed(double v, int decimals, char* out, std::size_t capacity, bool trim) {
  if (capacity >= kFastMax) {
    if (const std::size_t n = fast(v, decimals, out, trim); n > 0) return n;
  }
  const auto r = fmt::format_to_n(out, capacity, "{:.{}f}", v, decimals);
  return trimmed(out, std::string_view(out, std::min<std::size_t>(r.size, capacity)), trim);
}

void append_fixed(std::string& out, double v, int decimals, bool trim) {
  char buf[kFastMax];
  if (const std::size_t n = fast(v, decimals, buf, trim); n > 0) {
    out.append(buf, n);
    return;
  }
  std::string s = fmt::format("{:.{}f}", v, decimals);
  s.resize(trimmed(s.data(), s, trim));
  out += s;
}

}  // namespace eyecontact
