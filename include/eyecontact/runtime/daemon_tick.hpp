#pragma once
// DaemonTick: everything the daemon does in one 30 Hz tick — the lockstep stages (fast
// simulation only), the session's read -> update -> write, the systemd watchdog ping and the
// periodic loop_stats record with its progress line. No heap allocation, no blocking: a test
// (tests/unit/runtime/test_no_alloc.cpp) counts allocations over thousands of ticks.

#include <memory>

#include <spdlog/logger.h>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/record_writer.hpp"
#include "eyecontact/runtime/console_feed.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/session.hpp"
#include "eyecontact/runtime/systemd_notify.hpp"
#include "eyecontact/runtime/tick_loop.hpp"

namespace eyecontact {

class DaemonTick final : public TickBody {
 public:
  DaemonTick(Session& session, Pipeline& pipeline, TickLoop& loop, SystemdNotifier& notifier,
             RecordWriter& records, bool lockstep);

  void read(Nanos now) override;
  void update(Nanos now) override;
  void write(Nanos now) override;
  bool done() const override { return session_.done(); }
  // The operator console's hand-off (null: no console): a snapshot published every tick.
  void console(ConsoleLink* link) { console_ = link; }

  static constexpr Nanos kStatsInterval = std::chrono::seconds(10);

 private:
  void write_loop_stats(Nanos now);

  Session& session_;
  Pipeline& pipeline_;
  TickLoop& loop_;
  SystemdNotifier& notifier_;
  RecordWriter& records_;
  bool lockstep_;
  SteadyClock steady_;  // the watchdog is about real time, whatever the session clock
  Nanos last_stats_;
  std::shared_ptr<spdlog::logger> log_;  // looked up once: the registry takes a mutex
  ConsoleLink* console_ = nullptr;
  console::ConsoleSnapshot snapshot_;  // the tick's scratch copy
  double p99_ms_ = 0.0;                // refreshed every kP99Ticks (it walks the histogram)
  static constexpr std::uint64_t kP99Ticks = 15;
};

}  // namespace eyecontact
