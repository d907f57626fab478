#pragma once
// TickLoop: the timing policy of the central 30 Hz loop, and nothing else (ros2_control style).
//
//   next = start + period
//   every tick:  read(now) -> update(now) -> write(now);  next += period
//                if the tick ran past `next`: count an overrun, skip ahead by whole periods to the
//                first deadline still in the future (never burst to catch up), throttled warning
//                sleep_until(next)   (absolute deadline: no drift)
//
// Every tick's measured period (start to start) and cost (start to end of write) go into
// LoopStats, which is a fixed-size value (no heap): mean, stddev, min, max and a histogram for
// percentiles. The loop checks a stop flag before every tick and after every sleep, so a signal
// ends it within one period.

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>

#include <spdlog/logger.h>

#include "eyecontact/core/clock.hpp"

namespace eyecontact {

// The loop body: the read -> update -> write verbs of one tick.
class TickBody {
 public:
  virtual ~TickBody() = default;
  virtual void read(Nanos now) = 0;
  virtual void update(Nanos now) = 0;
  virtual void write(Nanos now) = 0;
  // True when the loop should end after this tick (e.g. session duration reached).
  virtual bool done() const = 0;
};

// Running statistics of a duration series, fixed size.
class DurationStats {
 public:
  static constexpr Nanos kBinWidth{std::chrono::microseconds(100)};
  static constexpr std::size_t kBins = 10000;  // 0 … 1 s in 0.1 ms bins; the last bin is "more"

  void add(Nanos d);
  std::uint64_t count() const { return n_; }
  double mean_ms() const { return n_ ? mean_ns_ / 1e6 : 0.0; }
  double stddev_ms() const;
  double min_ms() const { return n_ ? static_cast<double>(min_.count()) / 1e6 : 0.0; }
  double max_ms() const { return n_ ? static_cast<double>(max_.count()) / 1e6 : 0.0; }
  // The q-quantile (0 < q <= 1) from the histogram, for the loop's p99. The exact quantile is
  // taken by nearest rank: the k-th smallest sample, k = ceil(q·count()). Reported is the upper
  // edge of the kBinWidth (0.1 ms) bin holding it, so the value is biased upwards by at most one
  // bin: exact < quantile_ms(q) <= exact + 0.1 ms (a sample on a bin edge belongs to the bin
  // above it). Samples of 999.9 ms and more share the last bin, which has no upper edge: a
  // quantile that falls there is reported as max_ms(), still >= the exact quantile but without
  // the 0.1 ms resolution. 0 when there are no samples.
  double quantile_ms(double q) const;

 private:
  std::uint64_t n_ = 0;
  double mean_ns_ = 0.0;
  double m2_ = 0.0;
  Nanos min_{std::numeric_limits<std::int64_t>::max()};
  Nanos max_{0};
  std::array<std::uint32_t, kBins> bins_{};
};

struct LoopStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;      // ticks that ran past their next deadline
  std::uint64_t missed_ticks = 0;  // deadlines skipped because of overruns
  DurationStats period;            // start-to-start
  DurationStats cost;              // start of read to end of write
};

class TickLoop {
 public:
  struct Options {
    Nanos period{std::chrono::nanoseconds(33'333'333)};
    Nanos warn_interval{std::chrono::seconds(5)};
  };

  TickLoop(Clock& clock, Options options);

  // Runs ticks until body.done() or stop becomes true. Returns the number of ticks run.
  std::uint64_t run(TickBody& body, const std::atomic<bool>& stop);

  const LoopStats& stats() const { return stats_; }
  Nanos period() const { return options_.period; }

 private:
  Clock& clock_;
  Options options_;
  LoopStats stats_;
  Nanos last_warning_{std::numeric_limits<std::int64_t>::min() / 2};
  std::uint64_t overruns_at_last_warning_ = 0;
  std::shared_ptr<spdlog::logger> log_;  // looked up once: the registry takes a mutex
};

}  // namespace eyecontact
