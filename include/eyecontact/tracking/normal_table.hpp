#pragma once
// Standard normal draws for the particle filter's prediction, without a transcendental call per
// draw: one 64-bit engine output gives two draws, each the inverse normal CDF Φ⁻¹(u) read from a
// table of 4096 cells by linear interpolation (12 bits pick the cell, 20 bits the point inside it).
// The table is computed once per process (Newton's method on std::erfc, to 1e-12); the tails are
// cut at |z| = 3.7 (u in the outermost cells is clamped to 1/8192 from the ends), which a process
// noise does not miss. std::normal_distribution is both slower (a log and a sqrt per pair, plus
// rejections) and not specified bit for bit, so the same seed gave different tracks on different
// standard libraries; this gives the same draws everywhere. Tested for its moments and quantiles
// (tests/unit/tracking/test_beam_model.cpp).

#include <array>
#include <cstdint>
#include <random>

namespace eyecontact {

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
  void draw2(std::mt19937_64& engine, float& a, float& b) const {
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
