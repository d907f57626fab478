#pragma once
// Deterministic random numbers for the simulation. std::mt19937_64 is specified bit for bit by
// the standard, but std::uniform_real_distribution and std::normal_distribution are not (their
// algorithms differ between standard libraries), so the conversions are done here: the same
// seed gives the same session on every platform. No heap, no global state.

#include <cmath>
#include <cstdint>
#include <random>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/random.hpp"

namespace eyecontact::sim {

// SplitMix64 (core/random.hpp) turns one session seed into independent stream seeds, so that,
// e.g., the head-tracker noise does not shift the participant's choices.
using eyecontact::splitmix64;
// Stream ids of the simulation's generators (one per component).
enum class Stream : std::uint64_t { kParticipant = 1, kHeadTracker = 2 };
constexpr std::uint64_t stream_seed(std::uint64_t seed, Stream s) {
  return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(s)));
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal by Box–Muller (two uniform draws per call; no cached second value, so the
  // number of draws per call is fixed).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  double normal(double mean, double sd) { return mean + sd * normal(); }
  bool bernoulli(double p) { return uniform() < p; }
  // The engine's next 64 bits as they are.
  std::uint64_t bits() { return engine_(); }
  // Uniform integer in [0, n), n ≥ 1.
  std::size_t index(std::size_t n) {
    const auto i = static_cast<std::size_t>(uniform() * static_cast<double>(n));
    return i < n ? i : n - 1;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace eyecontact::sim
