#include <gtest/gtest.h>

#include <atomic>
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

TEST(DurationStats, QuantilesMeanAndSpread) {
  DurationStats s;
  for (int i = 1; i <= 100; ++i) s.add(std::chrono::milliseconds(i));
  EXPECT_EQ(s.count(), 100u);
  EXPECT_NEAR(s.mean_ms(), 50.5, 1e-9);
  EXPECT_NEAR(s.min_ms(), 1.0, 1e-9);
  EXPECT_NEAR(s.max_ms(), 100.0, 1e-9);
  EXPECT_NEAR(s.quantile_ms(0.99), 99.1, 1e-9);  // upper edge of the 0.1 ms bin holding 99 ms
  EXPECT_NEAR(s.stddev_ms(), 29.0115, 1e-3);
  s.add(5s);  // beyond the histogram: lands in the last bin, max is exact
  EXPECT_NEAR(s.quantile_ms(1.0), 5000.0, 1e-9);
}

}  // namespace
}  // namespace eyecontact
