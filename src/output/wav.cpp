#include "eyecontact/output/wav.hpp"

#include <array>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

namespace eyecontact::output {

namespace {
void put_u32(std::array<unsigned char, 44>& h, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) h[at + i] = static_cast<unsigned char>(v >> (8 * i));
}
void put_u16(std::array<unsigned char, 44>& h, std::size_t at, std::uint16_t v) {
  h[at] = static_cast<unsigned char>(v);
  h[at + 1] = static_cast<unsigned char>(v >> 8);
}
}  // namespace

std::string write_wav_mono16(const std::string& path, std::span<const std::int16_t> samples,
                             int sample_rate_hz) {
  constexpr std::uint16_t kChannels = 1;
  constexpr std::uint16_t kBits = 16;
  const auto data_bytes = static_cast<std::uint32_t>(samples.size() * sizeof(std::int16_t));
  std::array<unsigned char, 44> h{};
  std::memcpy(&h[0], "RIFF", 4);
  put_u32(h, 4, 36 + data_bytes);
  std::memcpy(&h[8], "WAVEfmt ", 8);
  put_u32(h, 16, 16);  // fmt chunk size
  put_u16(h, 20, 1);   // PCM
  put_u16(h, 22, kChannels);
  put_u32(h, 24, static_cast<std::uint32_t>(sample_rate_hz));
  put_u32(h, 28, static_cast<std::uint32_t>(sample_rate_hz) * kChannels * kBits / 8);  // bytes/s
  put_u16(h, 32, kChannels * kBits / 8);  // block align
  put_u16(h, 34, kBits);
  std::memcpy(&h[36], "data", 4);
  put_u32(h, 40, data_bytes);

  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return fmt::format("{}: cannot create: {}", path, std::strerror(errno));
  bool ok = std::fwrite(h.data(), 1, h.size(), f) == h.size();
  // Samples are little-endian on disk; so is every machine this runs on (x86-64, arm64).
  static_assert(std::endian::native == std::endian::little);
  if (ok && !samples.empty())
    ok = std::fwrite(samples.data(), sizeof(std::int16_t), samples.size(), f) == samples.size();
  const int saved = errno;
  if (std::fclose(f) != 0) ok = false;
  if (!ok) return fmt::format("{}: write failed: {}", path, std::strerror(saved ? saved : errno));
  return {};
}

}  // namespace eyecontact::output
