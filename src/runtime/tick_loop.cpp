#include "eyecontact/runtime/tick_loop.hpp"

#include <cmath>

#include "eyecontact/core/logging.hpp"

namespace eyecontact {

void DurationStats::add(Nanos d) {
  if (d.count() < 0) d = Nanos{0};
  ++n_;
  const double x = static_cast<double>(d.count());
  const double delta = x - mean_ns_;
  mean_ns_ += delta / static_cast<double>(n_);
  m2_ += delta * (x - mean_ns_);
  if (d < min_) min_ = d;
  if (d > max_) max_ = d;
  std::size_t bin = static_cast<std::size_t>(d / kBinWidth);
  if (bin >= kBins) bin = kBins - 1;
  ++bins_[bin];
}

double DurationStats::stddev_ms() const {
  if (n_ < 2) return 0.0;
  return std::sqrt(m2_ / static_cast<double>(n_ - 1)) / 1e6;
}

double DurationStats::quantile_ms(double q) const {
  if (n_ == 0) return 0.0;
  const double target = q * static_cast<double>(n_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (static_cast<double>(seen) >= target) {
      if (i == kBins - 1) return max_ms();
      return static_cast<double>((kBinWidth * (i + 1)).count()) / 1e6;
    }
  }
  return max_ms();
}

TickLoop::TickLoop(Clock& clock, Options options)
    : clock_(clock), options_(options), log_(logging::get("loop")) {}

std::uint64_t TickLoop::run(TickBody& body, const std::atomic<bool>& stop) {
  const Nanos period = options_.period;
  Nanos next = clock_.now();
  Nanos last_start{0};
  bool first = true;
  std::uint64_t ran = 0;
  while (!stop.load(std::memory_order_relaxed)) {
    const Nanos start = clock_.now();
    if (!first) stats_.period.add(start - last_start);
    first = false;
    last_start = start;

    body.read(start);
    body.update(start);
    body.write(start);

    const Nanos end = clock_.now();
    stats_.cost.add(end - start);
    ++stats_.ticks;
    ++ran;
    if (body.done()) break;

    next += period;
    if (end > next) {
      // Overrun: skip to the first deadline still ahead, counting the ones we missed.
      const auto late = (end - next) / period + 1;
      next += period * late;
      ++stats_.overruns;
      stats_.missed_ticks += static_cast<std::uint64_t>(late);
      if (end - last_warning_ >= options_.warn_interval) {
        log_->warn(
            "overrun: tick took {:.1f} ms (period {:.1f} ms), skipped {} deadline(s); "
            "{} overruns since the last warning",
            static_cast<double>((end - start).count()) / 1e6,
            static_cast<double>(period.count()) / 1e6, late,
            stats_.overruns - overruns_at_last_warning_);
        last_warning_ = end;
        overruns_at_last_warning_ = stats_.overruns;
      }
    }
    // Sleep to the absolute deadline; a signal interrupts the sleep and the flag is re-checked.
    while (!stop.load(std::memory_order_relaxed) && clock_.now() < next) clock_.sleep_until(next);
  }
  return ran;
}

}  // namespace eyecontact
