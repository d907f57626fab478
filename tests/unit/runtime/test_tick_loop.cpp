#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/runtime/tick_loop.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

// A body whose ticks take as long (on the virtual clock) as the test says.
class ScriptedBody final : public TickBody {
 public:
  ScriptedBody(VirtualClock& clock, std::vector<Nanos> costs) : clock_(clock), costs_(costs) {}
  void read(Nanos now) override { starts.push_back(now); }
  void update(Nanos) override {
    if (i_ < costs_.size()) clock_.advance_by(costs_[i_]);
    ++i_;
  }
  void write(Nanos) override { ++writes; }
  bool done() const override { return i_ >= costs_.size(); }

  std::vector<Nanos> starts;
  int writes = 0;

 private:
  VirtualClock& clock_;
  std::vector<Nanos> costs_;
  std::size_t i_ = 0;
};

TEST(TickLoop, TicksOnAnAbsoluteGridWithoutDrift) {
  VirtualClock clock(1s);
  ScriptedBody body(clock, std::vector<Nanos>(100, 1ms));
  TickLoop loop(clock, {10ms, 5s});
  std::atomic<bool> stop{false};
  EXPECT_EQ(loop.run(body, stop), 100u);
  ASSERT_EQ(body.starts.size(), 100u);
  for (std::size_t k = 0; k < body.starts.size(); ++k) EXPECT_EQ(body.starts[k], 1s + 10ms * k);
  EXPECT_EQ(loop.stats().overruns, 0u);
  EXPECT_EQ(body.writes, 100);
  EXPECT_NEAR(loop.stats().period.mean_ms(), 10.0, 1e-9);
  EXPECT_NEAR(loop.stats().cost.max_ms(), 1.0, 1e-9);
}

TEST(TickLoop, OverrunSkipsAheadByWholePeriodsAndCountsMissedTicks) {
  VirtualClock clock(0s);
  // Tick 3 takes 35 ms on a 10 ms grid: deadlines 40, 50 and 60 ms... are missed up to the
  // first one after 65 ms (tick 3 started at 30 ms and ended at 65 ms).
  std::vector<Nanos> costs(8, 1ms);
  costs[3] = 35ms;
  ScriptedBody body(clock, costs);
  TickLoop loop(clock, {10ms, 5s});
  std::atomic<bool> stop{false};
  loop.run(body, stop);
  ASSERT_EQ(body.starts.size(), 8u);
  EXPECT_EQ(body.starts[3], 30ms);
  EXPECT_EQ(body.starts[4], 70ms);  // not 40/50/60: no burst to catch up
  EXPECT_EQ(body.starts[5], 80ms);  // and back on the original grid
  EXPECT_EQ(loop.stats().overruns, 1u);
  EXPECT_EQ(loop.stats().missed_ticks, 3u);  // 40, 50, 60
  EXPECT_NEAR(loop.stats().period.max_ms(), 40.0, 1e-9);
}

TEST(TickLoop, ATickEndingExactlyOnTheDeadlineIsNotAnOverrun) {
  VirtualClock clock(0s);
  ScriptedBody body(clock, {10ms, 10ms, 10ms});
  TickLoop loop(clock, {10ms, 5s});
  std::atomic<bool> stop{false};
  loop.run(body, stop);
  EXPECT_EQ(loop.stats().overruns, 0u);
  EXPECT_EQ(body.starts[2], 20ms);
}

TEST(TickLoop, StopFlagEndsTheLoopBeforeTheNextTick) {
  VirtualClock clock(0s);
  std::atomic<bool> stop{false};
  class Stopper final : public TickBody {
   public:
    explicit Stopper(std::atomic<bool>& s) : stop_(s) {}
    void read(Nanos) override {}
    void update(Nanos) override {
      if (++n == 5) stop_.store(true);
    }
    void write(Nanos) override {}
    bool done() const override { return false; }
    int n = 0;

   private:
    std::atomic<bool>& stop_;
  } body(stop);
  TickLoop loop(clock, {10ms, 5s});
  EXPECT_EQ(loop.run(body, stop), 5u);
  EXPECT_EQ(body.n, 5);
}

double to_ms(Nanos d) { return static_cast<double>(d.count()) / 1e6; }

// The exact q-quantile by nearest rank: the ceil(q·n)-th smallest sample.
double nearest_rank_ms(std::vector<Nanos> samples, double q) {
  std::sort(samples.begin(), samples.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
  return to_ms(samples[std::clamp<std::size_t>(rank, 1, samples.size()) - 1]);
}

DurationStats stats_of(const std::vector<Nanos>& samples) {
  DurationStats s;
  for (const Nanos d : samples) s.add(d);
  return s;
}

constexpr double kBinMs = static_cast<double>(DurationStats::kBinWidth.count()) / 1e6;
constexpr double kQuantiles[] = {0.01, 0.25, 0.5, 0.9, 0.99, 0.999, 1.0};

// What tick_loop.hpp promises for quantiles inside the histogram's range: above the exact
// quantile by more than nothing and at most one bin.
void expect_within_one_bin(const std::vector<Nanos>& samples, const char* what) {
  const DurationStats s = stats_of(samples);
  for (const double q : kQuantiles) {
    const double exact = nearest_rank_ms(samples, q);
    const double reported = s.quantile_ms(q);
    EXPECT_GT(reported, exact) << what << ", q = " << q;
    EXPECT_LE(reported, exact + kBinMs + 1e-9) << what << ", q = " << q;
  }
}

TEST(DurationStats, MeanSpreadAndExtremes) {
  DurationStats s;
  EXPECT_EQ(s.quantile_ms(0.99), 0.0);  // no samples
  for (int i = 1; i <= 100; ++i) s.add(std::chrono::milliseconds(i));
  EXPECT_EQ(s.count(), 100u);
  EXPECT_NEAR(s.mean_ms(), 50.5, 1e-9);
  EXPECT_NEAR(s.min_ms(), 1.0, 1e-9);
  EXPECT_NEAR(s.max_ms(), 100.0, 1e-9);
  EXPECT_NEAR(s.stddev_ms(), 29.0115, 1e-3);
}

TEST(DurationStats, QuantilesAreTheExactOnesToWithinOneBinAbove) {
  std::mt19937_64 rng(11);
  // Whole milliseconds, 1 … 100: every sample sits on a bin's lower edge (the worst case, a
  // whole bin above).
  std::vector<Nanos> grid;
  for (int i = 1; i <= 100; ++i) grid.push_back(std::chrono::milliseconds(i));
  expect_within_one_bin(grid, "1..100 ms");
  // Uniform over 0 … 50 ms at nanosecond resolution.
  std::vector<Nanos> uniform;
  std::uniform_int_distribution<std::int64_t> u(0, 50'000'000);
  for (int i = 0; i < 10000; ++i) uniform.push_back(Nanos(u(rng)));
  expect_within_one_bin(uniform, "uniform");
  // A loop's periods: 33.3 ms ± jitter, with a heavy (Pareto) tail of late wake-ups up to the
  // histogram's end.
  std::vector<Nanos> skewed;
  std::normal_distribution<double> jitter(0.0, 0.2);
  std::uniform_real_distribution<double> unit(1e-9, 1.0);
  for (int i = 0; i < 20000; ++i) {
    double ms = 33.333 + jitter(rng);
    if (i % 10 == 0) ms += std::min(900.0, 0.5 / std::pow(unit(rng), 1.0 / 1.2));  // α = 1.2
    skewed.push_back(Nanos(static_cast<std::int64_t>(ms * 1e6)));
  }
  expect_within_one_bin(skewed, "skewed");
  // All equal, inside a bin and on an edge.
  expect_within_one_bin(std::vector<Nanos>(500, Nanos(33'333'333)), "all 33.333333 ms");
  expect_within_one_bin(std::vector<Nanos>(500, std::chrono::microseconds(33'300)),
                        "all 33.3 ms");
  // One sample.
  expect_within_one_bin({Nanos(123'456)}, "one sample");
}

TEST(DurationStats, QuantilesBeyondTheHistogramAreTheMaximum) {
  // 97 % inside the range, 3 % of stalls from 1 s to 5 s (the last bin, "more"): p99 and above
  // fall there and are reported as the maximum, which bounds them from above; p50 keeps its
  // resolution.
  std::vector<Nanos> samples;
  for (int i = 0; i < 970; ++i) samples.push_back(Nanos(33'000'000 + 10'000 * i));
  for (int i = 0; i < 30; ++i) samples.push_back(std::chrono::milliseconds(1000 + 137 * i));
  const DurationStats s = stats_of(samples);
  const double max_ms = nearest_rank_ms(samples, 1.0);
  EXPECT_NEAR(s.max_ms(), max_ms, 1e-9);
  for (const double q : {0.99, 0.999, 1.0}) {
    EXPECT_GE(s.quantile_ms(q), nearest_rank_ms(samples, q)) << q;
    EXPECT_NEAR(s.quantile_ms(q), max_ms, 1e-9) << q;
  }
  const double p50 = nearest_rank_ms(samples, 0.5);
  EXPECT_GT(s.quantile_ms(0.5), p50);
  EXPECT_LE(s.quantile_ms(0.5), p50 + kBinMs + 1e-9);
  // The last bin begins at 999.9 ms: a sample there is reported as itself (the maximum), one
  // just below as its bin's upper edge.
  EXPECT_NEAR(stats_of({std::chrono::microseconds(999'950)}).quantile_ms(1.0), 999.95, 1e-9);
  EXPECT_NEAR(stats_of({std::chrono::microseconds(999'850)}).quantile_ms(1.0), 999.9, 1e-9);
  EXPECT_NEAR(stats_of({5s}).quantile_ms(0.5), 5000.0, 1e-9);
}

}  // namespace
}  // namespace eyecontact
