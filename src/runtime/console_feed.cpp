#include "eyecontact/runtime/console_feed.hpp"

#include "eyecontact/behaviour/method_table.hpp"
#include "eyecontact/runtime/behaviour_shell.hpp"
#include "eyecontact/runtime/signals.hpp"

namespace eyecontact {

void fill_console_snapshot(console::ConsoleSnapshot& s, const Session& session,
                           const LoopStats& loop, double p99_ms, std::uint64_t records_lost,
                           Nanos now) {
  const WorldSnapshot& w = session.world();
  s.t_s = session.t(now);
  s.tick = loop.ticks;
  s.sim = session.info().sim;
  s.have_situation = w.situation.has_value();
  if (w.situation) s.situation = *w.situation;
  s.have_bodies = w.bodies.has_value();
  if (w.bodies) s.bodies = *w.bodies;
  s.have_head = w.head.has_value();
  if (w.head) s.head = *w.head;
  s.have_ptu = w.ptu.has_value();
  if (w.ptu) s.ptu = *w.ptu;
  s.have_gaze = w.gaze.has_value();
  s.gaze_crossing = w.gaze && w.gaze->crossing;
  if (const BehaviourShell* b = session.behaviour()) {
    const EyeContactFsm& fsm = b->fsm();
    s.fsm_state.set(fsm.state());
    s.holding = fsm.holding();
    const EcContext::Running& run = fsm.running();
    s.action_running = run.active;
    if (run.active) {
      s.action.set(to_string(run.action));
      s.action_seq = run.seq;
      s.action_since_s = to_seconds(run.start);
    }
    const EcContext::Episode& ep = fsm.episode();
    s.episode_started = ep.started;
    s.episode_outcome.set(ep.outcome == Outcome::kNone ? std::string_view{} : to_string(ep.outcome));
  } else {
    s.fsm_state.set("IDLE");
  }
  s.ticks = loop.ticks;
  s.overruns = loop.overruns;
  s.missed_ticks = loop.missed_ticks;
  s.period_mean_ms = loop.period.mean_ms();
  s.period_max_ms = loop.period.max_ms();
  s.period_p99_ms = p99_ms;
  s.cost_mean_ms = loop.cost.mean_ms();
  s.cost_max_ms = loop.cost.max_ms();
  s.records_lost = records_lost;
  const auto& health = session.health();
  for (std::size_t i = 0; i < s.devices.size() && i < kWatchedDevices; ++i) {
    console::ConsoleDevice& d = s.devices[i];
    d.watched = session.watched(i);
    d.up = health[i].up;
    d.last_fault = static_cast<std::uint8_t>(health[i].last);
    d.downs = health[i].downs;
    d.garbage = health[i].garbage;
  }
  s.faults = session.faults() ? session.faults()->faults() : 0;
}

ConsoleEyes::ConsoleEyes(const output::EyeRendererParams& renderer,
                         const output::BlinkParams& blink)
    : renderer_(renderer), animator_(blink) {}

bool ConsoleEyes::render(LatestBox<output::EyeCommand>& box, Nanos now, std::string& message) {
  if (box.take(command_)) {
    animator_.apply(command_);
    have_ = true;
  }
  if (!have_) return false;
  renderer_.render(animator_.pose_at(now), frame_);
  if (frame_.type() != CV_8UC3 || frame_.cols > 65535 || frame_.rows > 65535) return false;
  const auto w = static_cast<std::uint16_t>(frame_.cols), h = static_cast<std::uint16_t>(frame_.rows);
  message.assign(8 + static_cast<std::size_t>(w) * h, '\0');
  message[0] = static_cast<char>(w & 0xff);
  message[1] = static_cast<char>(w >> 8);
  message[2] = static_cast<char>(h & 0xff);
  message[3] = static_cast<char>(h >> 8);
  message[4] = 1;
  std::size_t o = 8;
  for (int y = 0; y < frame_.rows; ++y) {
    const auto* row = frame_.ptr<std::uint8_t>(y);
    for (int x = 0; x < frame_.cols; ++x, ++o) {
      // ITU-R BT.601 luma from B, G, R.
      const int luma = (29 * row[3 * x] + 150 * row[3 * x + 1] + 77 * row[3 * x + 2]) >> 8;
      message[o] = static_cast<char>(luma);
    }
  }
  return true;
}

LiveConsoleFeed::LiveConsoleFeed(ConsoleLink& link, LatestBox<LaserScan>* scans,
                                 const LaserGeometry& geometry, std::string scene,
                                 std::unique_ptr<ConsoleEyes> eyes)
    : link_(link), scans_(scans), geometry_(geometry), scene_(std::move(scene)),
      eyes_(std::move(eyes)) {}

bool LiveConsoleFeed::eye_image(std::string& message) {
  return eyes_ != nullptr && eyes_->render(link_.eyes, now_, message);
}

bool LiveConsoleFeed::poll(Nanos now, std::string& snapshot, std::vector<std::string>& records) {
  now_ = now;
  while (link_.records.try_pop(record_)) {
    std::string_view line = record_.line();
    if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
    records.emplace_back(line);
  }
  if (scans_ != nullptr && scans_->take(*scan_))
    console::scan_to_console_points(*scan_, geometry_, points_);
  if (!link_.snapshots.take(snapshot_)) return false;
  snapshot = console::snapshot_json(snapshot_, &points_);
  return true;
}

bool LiveConsoleFeed::request_override(console::OverrideAction action, std::string*) {
  raise_operator_override(action == console::OverrideAction::kAbort ? OperatorOverride::kAbort
                                                                    : OperatorOverride::kForceNext,
                          OverrideSource::kConsole);
  return true;
}

}  // namespace eyecontact
