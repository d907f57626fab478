// The fast random numbers (core/random.hpp): the engine and the normal table.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "eyecontact/core/random.hpp"

namespace eyecontact {
namespace {

TEST(SplitMix64, GivesThePublishedSequence) {
  // The reference generator's first two outputs from state 0 (each call adds the golden gamma).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
}

TEST(Xoshiro256, SameSeedSameStreamAndItsBitsAreUniform) {
  Xoshiro256 a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a();
    ASSERT_EQ(x, b());
    differs = differs || x != c();
  }
  EXPECT_TRUE(differs);
  // The top and the bottom 4 bits of 2^16 outputs over 16 bins: χ² with 15 degrees of freedom,
  // below 37.7 (p = 0.001) for a uniform stream.
  for (const int shift : {60, 0}) {
    std::array<int, 16> bins{};
    Xoshiro256 r(7);
    const int n = 1 << 16;
    for (int i = 0; i < n; ++i) ++bins[static_cast<std::size_t>((r() >> shift) & 15u)];
    double chi2 = 0.0;
    for (const int k : bins) chi2 += (k - n / 16.0) * (k - n / 16.0) / (n / 16.0);
    EXPECT_LT(chi2, 37.7) << "shift " << shift;
  }
}

TEST(NormalTable, DrawsHaveTheStandardNormalsMomentsAndQuantiles) {
  const NormalTable& t = NormalTable::get();
  EXPECT_EQ(t.quantile(NormalTable::kCells / 2), 0.0F);
  for (int k = 0; k < NormalTable::kCells / 2; ++k) {
    ASSERT_EQ(t.quantile(k), -t.quantile(NormalTable::kCells - k));
    ASSERT_LT(t.quantile(k), t.quantile(k + 1));
  }
  EXPECT_NEAR(t.quantile(NormalTable::kCells * 3 / 4), 0.6744897502, 1e-6);  // Φ⁻¹(0.75)
  EXPECT_NEAR(t.quantile(NormalTable::kCells / 8), -1.1503493804, 1e-6);     // Φ⁻¹(0.125)
  EXPECT_NEAR(t.quantile(NormalTable::kCells / 64), -2.1538746941, 1e-6);    // Φ⁻¹(1/64)
  Xoshiro256 rng(7);
  const int n = 1 << 20;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int below1 = 0, below_m2 = 0;
  for (int i = 0; i < n / 2; ++i) {
    float a = 0.0F, b = 0.0F;
    t.draw2(rng, a, b);
    for (const double z : {static_cast<double>(a), static_cast<double>(b)}) {
      sum += z;
      sum2 += z * z;
      sum4 += z * z * z * z;
      below1 += z < 1.0 ? 1 : 0;
      below_m2 += z < -2.0 ? 1 : 0;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(sum2 / n, 1.0, 0.005);
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);  // kurtosis: the tails are there
  EXPECT_NEAR(static_cast<double>(below1) / n, 0.841345, 0.002);
  EXPECT_NEAR(static_cast<double>(below_m2) / n, 0.022750, 0.0008);
}

}  // namespace
}  // namespace eyecontact
