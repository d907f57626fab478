#pragma once
// SCIP 2.0 character-level primitives: the line sum (docs/protocols.md A2) and the 2/3/4-character
// "6 bits + 0x30" encodings (A4). Pure, allocation-free, constexpr where it matters.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace eyecontact::scip {

// Every encoded character carries 6 bits offset by 0x30, so it lies in '0'..'o' (A4).
inline constexpr char kEncodingOffset = 0x30;
inline constexpr std::uint32_t kSixBitMask = 0x3F;
// Scan data is cut into lines of at most 64 payload characters, each with its own sum (A7).
inline constexpr std::size_t kDataLineChars = 64;

// The sum character of a line: add the byte values of the covered characters, keep the low 6
// bits, add 0x30 (A2). Which characters are covered depends on the line kind (see A2's table):
// status = the 2 status chars, data/timestamp = the payload, VV/PP/II = "LABEL:value" without ';'.
constexpr char sum(std::string_view covered) noexcept {
  std::uint32_t s = 0;
  for (char c : covered) s += static_cast<unsigned char>(c);
  return static_cast<char>((s & kSixBitMask) + static_cast<std::uint32_t>(kEncodingOffset));
}

constexpr bool is_encoded_char(char c) noexcept { return c >= 0x30 && c <= 0x6F; }

// The ASCII classes that command symbols (two capitals), status codes and decimal parameters use.
constexpr bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }
constexpr bool is_upper(char c) noexcept { return c >= 'A' && c <= 'Z'; }

// Largest value an n-character encoding can carry: 2 → 4095, 3 → 262143, 4 → 16777215 (A4).
constexpr std::uint32_t max_encodable(int width) noexcept {
  return width <= 0 ? 0u : (width >= 5 ? 0x3FFF'FFFFu : (1u << (6 * width)) - 1u);
}

// Writes `value` as `width` (1..5) characters into out[0..width), most significant group first.
// Values above max_encodable(width) saturate: the MS/GS 2-char encoding cannot carry more than
// 4095 mm (A4), and saturating is what a reader of such a scan can make sense of.
constexpr void encode(std::uint32_t value, int width, char* out) noexcept {
  const std::uint32_t v = value > max_encodable(width) ? max_encodable(width) : value;
  for (int i = 0; i < width; ++i) {
    const int shift = 6 * (width - 1 - i);
    out[i] = static_cast<char>(((v >> shift) & kSixBitMask) +
                               static_cast<std::uint32_t>(kEncodingOffset));
  }
}

// Decodes 1..5 encoded characters (A4: v = (v << 6) | (c − 0x30)); nullopt when the text is
// empty, too long or holds a character outside '0'..'o'.
constexpr std::optional<std::uint32_t> decode(std::string_view chars) noexcept {
  if (chars.empty() || chars.size() > 5) return std::nullopt;
  std::uint32_t v = 0;
  for (char c : chars) {
    if (!is_encoded_char(c)) return std::nullopt;
    v = (v << 6) | (static_cast<std::uint32_t>(c) - static_cast<std::uint32_t>(kEncodingOffset));
  }
  return v;
}

}  // namespace eyecontact::scip
