#pragma once
// SHA-256 (FIPS 180-4), for the config_sha256 field of session_start: a study can prove which
// configuration produced a session.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace eyecontact {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view data);
  std::array<std::uint8_t, 32> digest();  // finalises; the object is spent afterwards
  static std::string hex(std::string_view data);

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace eyecontact
