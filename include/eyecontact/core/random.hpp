#pragma once
// Fast, portable random numbers for the particle filter's prediction and the URG emulator's range
// noise. An engine (xoshiro256**), and standard normal draws without a transcendental call per
// draw: one 64-bit engine output gives two draws, each the inverse normal CDF Φ⁻¹(u) read from a
// table of 4096 cells by linear interpolation (12 bits pick the cell, 20 bits the point inside it).
// The table is computed once per process (Newton's method on std::erfc, to 1e-12); the tails are
// cut at |z| = 3.7 (u in the outermost cells is clamped to 1/8192 from the ends), which neither a
// process noise nor a sensor's range noise misses. std::normal_distribution is both slower (a log
// and a sqrt per pair, plus rejections) and not specified bit for bit, so the same seed gave
// different results on different standard libraries; this gives the same draws everywhere.
// Tested for its moments and quantiles (tests/unit/core/test_random.cpp).

#include <array>
#include <cstdint>

namespace eyecontact {

// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit value to a well-mixed one; seeds engines and
// derives independent stream seeds from one session seed.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators", 2018), its
// state the SplitMix64 sequence of one 64-bit seed: a few cycles per output where
// std::mt19937_64 refills a 2.5 KB state, and specified by its recurrence alone, so the same seed
// gives the same numbers everywhere.
class Xoshiro256 {
 public:
  using result_type = std::uint64_t;
  explicit Xoshiro256(std::uint64_t seed) {
    for (std::uint64_t& word : s_) {
      word = splitmix64(seed);
      seed += 0x9E3779B97F4A7C15ull;
    }
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() {
    const std::uint64_t out = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return out;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

class NormalTable {
 public:
  static constexpr int kCellBits = 12;
  static constexpr int kCells = 1 << kCellBits;

  // The one table of the process (thread-safe initialisation on first use).
  static const NormalTable& get();

  // z for a 32-bit uniform word: the top 12 bits choose the cell, the next 20 interpolate.
  float from_bits(std::uint32_t word) const {
    const std::uint32_t cell = word >> (32 - kCellBits);
    const float frac = static_cast<float>(word & ((1u << (32 - kCellBits)) - 1u)) *
                       (1.0F / static_cast<float>(1u << (32 - kCellBits)));
    const float lo = q_[cell];
    return lo + frac * (q_[cell + 1] - lo);
  }
  // Two independent draws from one engine output.
  void draw2(Xoshiro256& engine, float& a, float& b) const {
    const std::uint64_t w = engine();
    a = from_bits(static_cast<std::uint32_t>(w >> 32));
    b = from_bits(static_cast<std::uint32_t>(w));
  }
  // Φ⁻¹ at the cell boundary k/4096 (clamped at the ends), k = 0..4096.
  float quantile(int k) const { return q_[static_cast<std::size_t>(k)]; }

 private:
  NormalTable();
  std::array<float, kCells + 1> q_{};
};

}  // namespace eyecontact
