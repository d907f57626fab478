#include "eyecontact/runtime/daemon_tick.hpp"

#include "eyecontact/core/logging.hpp"

namespace eyecontact {

DaemonTick::DaemonTick(Session& session, Pipeline& pipeline, TickLoop& loop,
                       SystemdNotifier& notifier, RecordWriter& records, bool lockstep)
    : session_(session), pipeline_(pipeline), loop_(loop), notifier_(notifier),
      records_(records), lockstep_(lockstep), last_stats_(session.origin()),
      log_(logging::get("loop")) {}

void DaemonTick::read(Nanos now) {
  if (lockstep_) pipeline_.step_all(now);
  session_.read(now);
}

void DaemonTick::update(Nanos now) { session_.update(now); }

void DaemonTick::write(Nanos now) {
  session_.write(now);
  if (!lockstep_) pipeline_.channels().srm_bell.ring();  // one SRM frame per tick
  notifier_.watchdog_if_due(steady_.now());
  if (now - last_stats_ >= kStatsInterval) {
    last_stats_ = now;
    write_loop_stats(now);
  }
  if (console_ != nullptr) {
    const LoopStats& s = loop_.stats();
    if (s.ticks % kP99Ticks == 0) p99_ms_ = s.period.quantile_ms(0.99);
    fill_console_snapshot(snapshot_, session_, s, p99_ms_, records_.stats().lost(), now);
    console_->snapshots.publish(snapshot_);
  }
}

void DaemonTick::write_loop_stats(Nanos now) {
  const LoopStats& s = loop_.stats();
  const RecordWriter::Stats rs = records_.stats();
  Record r(session_.t(now), "loop_stats");
  r.field("ticks", s.ticks)
      .field("overruns", s.overruns)
      .field("missed_ticks", s.missed_ticks)
      .field("period_mean_ms", s.period.mean_ms(), 3)
      .field("period_max_ms", s.period.max_ms(), 3)
      .field("cost_mean_ms", s.cost.mean_ms(), 4)
      .field("cost_max_ms", s.cost.max_ms(), 4)
      .field("records_lost", rs.lost());
  records_.submit(r);
  // The progress line (short: spdlog's async queue holds it without touching the heap).
  log_->info("t={:.0f}/{:.0f} s, {} ticks, {} overruns, period {:.2f} ms (max {:.2f})",
                             session_.t(now), to_seconds(session_.info().duration), s.ticks,
                             s.overruns, s.period.mean_ms(), s.period.max_ms());
}

}  // namespace eyecontact
