#include "eyecontact/runtime/pipeline.hpp"

#include <exception>
#include <limits>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/behaviour/srm.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/runtime/realtime.hpp"

namespace eyecontact {

using namespace std::chrono_literals;

Channels::Channels(const QueueConfig& q)
    : scans(static_cast<std::size_t>(q.scans)),
      bodies_to_srm(static_cast<std::size_t>(q.bodies)),
      heads_to_srm(static_cast<std::size_t>(q.heads)),
      ptu_commands(static_cast<std::size_t>(q.ptu_commands)) {}

void Channels::silence_bells(bool on) {
  particle_filter_bell.silence(on);
  srm_bell.silence(on);
  ptu_bell.silence(on);
  idle_bell.silence(on);
}

void Channels::release_sides() {
  scans.release_sides();
  bodies_to_srm.release_sides();
  bodies.release_sides();
  heads_to_srm.release_sides();
  heads.release_sides();
  heads_to_body.release_sides();
  situation.release_sides();
  ptu_commands.release_sides();
  ptu_state.release_sides();
  gaze.release_sides();
  speech_heard.release_sides();
  eyes_shown.release_sides();
  scans_to_console.release_sides();
}

namespace {

// Time a threaded source waits for its device inside one step; short, so that stop is prompt.
// In lockstep the wait is 0: a step polls what the devices hold at the tick's time.
constexpr auto kSourceWait = 50ms;
constexpr auto kPtuIdleWait = 20ms;

class LaserCaptureStage final : public Stage {
 public:
  LaserCaptureStage(Channels& ch, LaserSource* src, const std::chrono::milliseconds& wait)
      : ch_(ch), src_(src), wait_(wait) {}
  std::string_view name() const override { return "laser-capture"; }
  Doorbell& bell() override { return ch_.idle_bell; }
  std::size_t step(Nanos) override {
    if (!src_) return 0;
    if (!src_->read(scan_, wait_)) return 0;
    ch_.scans.try_push(scan_);
    if (ch_.console_scans) ch_.scans_to_console.publish(scan_);
    if (ch_.scans_to_ros2 != nullptr && ch_.scans_to_ros2->try_push(scan_)) ch_.ros2_bell->ring();
    ch_.particle_filter_bell.ring();
    return 1;
  }

 private:
  Channels& ch_;
  LaserSource* src_;
  const std::chrono::milliseconds& wait_;
  LaserScan scan_;
};

class ParticleFilterStage final : public Stage {
 public:
  ParticleFilterStage(Channels& ch, BodyTracker* t, RecordSink* records, Nanos origin)
      : ch_(ch), tracker_(t), records_(records), origin_(origin) {}
  std::string_view name() const override { return "particle-filter"; }
  Doorbell& bell() override { return ch_.particle_filter_bell; }
  std::size_t step(Nanos now) override {
    std::size_t n = 0;
    while (ch_.scans.try_pop(scan_)) {
      ++n;
      if (!tracker_) continue;  // scans without a tracker are consumed, not left to pile up
      // The newest head pose since the last scan, while the face is seen: front from back.
      if (ch_.heads_to_body.take(head_) && head_.visible) {
        tracker_->set_heading_hint(head_.yaw_rad, head_.confidence);
      }
      tracker_->update(scan_, bodies_);
      if (bodies_.stamp.count() == 0) bodies_.stamp = scan_.stamp;
      ch_.bodies.publish(bodies_);
      ch_.bodies_to_srm.try_push(bodies_);
      ch_.srm_bell.ring();
      write_records(now);
      say_what_changed();
    }
    return n;
  }

 private:
  // One `body` record per tracked person per scan (room frame, distance from the laser).
  void write_records(Nanos now) {
    if (!records_) return;
    const Nanos stamp = scan_.stamp.count() != 0 ? scan_.stamp : now;
    for (std::size_t i = 0; i < bodies_.count; ++i) {
      const BodyEstimate& b = bodies_.bodies[i];
      Record r(to_seconds(stamp - origin_), "body");
      r.field("id", std::uint64_t{b.id})
          .field("x", b.pose.x_m, 3)
          .field("y", b.pose.y_m, 3)
          .field("theta_deg", rad_to_deg(b.pose.yaw_rad), 1)
          .field("distance", b.distance_m, 3)
          .field("confidence", b.confidence, 3)
          .field("target", i == 0);
      records_->submit(r);
    }
  }

  // The operator log's line when people come and go or the target changes (rare; the records
  // have every scan).
  void say_what_changed() {
    const std::uint32_t target = bodies_.count > 0 ? bodies_.bodies[0].id : 0;
    if (bodies_.count == said_count_ && target == said_target_) return;
    said_count_ = bodies_.count;
    said_target_ = target;
    if (target == 0) {
      log_->info("no person tracked");
    } else {
      const BodyEstimate& b = bodies_.bodies[0];
      log_->info("{} tracked; target #{} at ({:.2f}, {:.2f}) m, {:.2f} m away",
                 bodies_.count == 1 ? "1 person" : "2 people", target, b.pose.x_m, b.pose.y_m,
                 b.distance_m);
    }
  }

  Channels& ch_;
  BodyTracker* tracker_;
  RecordSink* records_;
  Nanos origin_;
  LaserScan scan_;
  HeadObservation head_;
  BodySet bodies_;
  std::size_t said_count_ = 0;
  std::uint32_t said_target_ = 0;
  std::shared_ptr<spdlog::logger> log_ = logging::get("body");
};

class CameraCaptureStage final : public Stage {
 public:
  CameraCaptureStage(Channels& ch, HeadSource* src, const std::chrono::milliseconds& wait,
                     RecordSink* records, Nanos origin)
      : ch_(ch), src_(src), wait_(wait), records_(records), origin_(origin) {}
  std::string_view name() const override { return "camera-capture"; }
  Doorbell& bell() override { return ch_.idle_bell; }
  std::size_t step(Nanos now) override {
    if (!src_) return 0;
    if (!src_->read(head_, wait_)) return 0;
    ch_.heads.publish(head_);
    ch_.heads_to_body.publish(head_);
    ch_.heads_to_srm.try_push(head_);
    ch_.srm_bell.ring();
    write_record(now);
    return 1;
  }

 private:
  // `head` (docs/daemon.md): the HDTM's observation in the room frame, on each change of visibility and
  // otherwise at most every kHeadRecordInterval (the camera's 30 Hz would triple the record).
  static constexpr Nanos kHeadRecordInterval = std::chrono::milliseconds(100);
  void write_record(Nanos now) {
    if (!records_) return;
    const Nanos stamp = head_.stamp.count() != 0 ? head_.stamp : now;
    if (have_last_ && head_.visible == last_visible_ && stamp - last_record_ < kHeadRecordInterval)
      return;
    have_last_ = true;
    last_visible_ = head_.visible;
    last_record_ = stamp;
    Record r(to_seconds(stamp - origin_), "head");
    r.field("visible", head_.visible);
    if (head_.visible) {
      r.field("yaw_deg", rad_to_deg(head_.yaw_rad), 1)
          .field("pitch_deg", rad_to_deg(head_.pitch_rad), 1)
          .field("roll_deg", rad_to_deg(head_.roll_rad), 1)
          .field("x", head_.x_m, 3)
          .field("y", head_.y_m, 3)
          .field("z", head_.z_m, 3);
    } else {
      r.null_field("yaw_deg").null_field("pitch_deg").null_field("roll_deg").null_field("x")
          .null_field("y").null_field("z");
    }
    r.field("confidence", head_.confidence, 3);
    records_->submit(r);
  }

  Channels& ch_;
  HeadSource* src_;
  const std::chrono::milliseconds& wait_;
  RecordSink* records_;
  Nanos origin_;
  HeadObservation head_;
  bool have_last_ = false;
  bool last_visible_ = false;
  Nanos last_record_{0};
};

class SrmStage final : public Stage {
 public:
  SrmStage(Channels& ch, SituationRecognizer* srm, RecordSink* records, Nanos origin, Nanos frame)
      : ch_(ch), srm_(srm), records_(records), origin_(origin), frame_(frame) {}
  std::string_view name() const override { return "srm"; }
  Doorbell& bell() override { return ch_.srm_bell; }
  // Observations as they come; one estimate (one debounce frame, paper §4.2) per loop frame:
  // the loop rings the bell every tick, lockstep calls this once per tick.
  std::size_t step(Nanos now) override {
    std::size_t n = 0;
    while (ch_.bodies_to_srm.try_pop(bodies_)) {
      ++n;
      if (srm_) srm_->on_bodies(bodies_);
    }
    while (ch_.heads_to_srm.try_pop(head_)) {
      ++n;
      if (srm_) srm_->on_head(head_);
    }
    if (srm_ && now >= next_frame_) {
      // A late wake-up does not make up frames; an early one waits (90 % of a frame).
      next_frame_ = now + frame_ * 9 / 10;
      estimate_ = srm_->estimate(now);
      ch_.situation.publish(estimate_);
      if (estimate_.recognised != said_) {
        said_ = estimate_.recognised;
        log_->info("situation {}", to_string(said_));
      }
      if (records_) {
        SituationEstimate e = estimate_;
        e.stamp = now - origin_;  // records speak session time
        recorder_.observe(e, *records_);
      }
      ++n;
    }
    return n;
  }

 private:
  Channels& ch_;
  SituationRecognizer* srm_;
  RecordSink* records_;
  Nanos origin_;
  Nanos frame_;
  Nanos next_frame_{std::numeric_limits<std::int64_t>::min()};
  BodySet bodies_;
  HeadObservation head_;
  SituationEstimate estimate_;
  SituationRecorder recorder_;
  Situation said_ = Situation::UNKNOWN;
  std::shared_ptr<spdlog::logger> log_ = logging::get("srm");
};

class PtuDriverStage final : public Stage {
 public:
  PtuDriverStage(Channels& ch, PanTiltUnit* ptu, const std::chrono::milliseconds& wait)
      : ch_(ch), ptu_(ptu), wait_(wait) {}
  std::string_view name() const override { return "ptu-driver"; }
  Doorbell& bell() override { return ch_.ptu_bell; }
  std::size_t step(Nanos) override {
    std::size_t n = 0;
    while (ch_.ptu_commands.try_pop(cmd_)) {
      ++n;
      if (ptu_) ptu_->command(cmd_);
    }
    if (ptu_ && ptu_->poll(state_, n ? 0ms : std::min(wait_, std::chrono::milliseconds(kPtuIdleWait)))) {
      ch_.ptu_state.publish(state_);
      ++n;
    }
    return n;
  }

 private:
  Channels& ch_;
  PanTiltUnit* ptu_;
  const std::chrono::milliseconds& wait_;
  PtuCommand cmd_;
  PtuState state_;
};

}  // namespace

Worker::Worker(Stage& stage, const Clock& clock) : stage_(stage), clock_(clock) {}

Worker::~Worker() {
  request_stop();
  join();
}

void Worker::start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void Worker::request_stop() {
  stop_.store(true, std::memory_order_relaxed);
  stage_.bell().ring();
}

void Worker::join() {
  if (thread_.joinable()) thread_.join();
}

void Worker::run() {
  const std::string name(stage_.name());
  set_thread_name(name.c_str());
  auto log = logging::get("core");
  Nanos last_complaint{std::numeric_limits<std::int64_t>::min() / 2};
  while (!stop_.load(std::memory_order_relaxed)) {
    std::size_t n = 0;
    try {
      n = stage_.step(clock_.now());
    } catch (const std::exception& e) {
      failures_.fetch_add(1, std::memory_order_relaxed);
      const Nanos now = clock_.now();
      if (now - last_complaint > 5s) {
        log->error("{}: {} (failure {}); carrying on", name, e.what(), failures_.load());
        last_complaint = now;
      }
      stage_.bell().wait(100ms);
      continue;
    }
    steps_.fetch_add(1, std::memory_order_relaxed);
    items_.fetch_add(n, std::memory_order_relaxed);
    if (n == 0) stage_.bell().wait(100ms);
  }
}

Pipeline::Pipeline(const QueueConfig& queues, Components components, const Clock& clock,
                   RecordSink* records, Nanos origin, Nanos frame)
    : channels_(queues), components_(components), clock_(clock) {
  // Data-flow order: sources first, so that lockstep mode moves a scan through in one tick.
  stages_[0] = std::make_unique<LaserCaptureStage>(channels_, components_.laser, source_wait_);
  stages_[1] = std::make_unique<CameraCaptureStage>(channels_, components_.head, source_wait_,
                                                    records, origin);
  stages_[2] = std::make_unique<ParticleFilterStage>(channels_, components_.body_tracker, records,
                                                     origin);
  stages_[3] = std::make_unique<SrmStage>(channels_, components_.srm, records, origin, frame);
  stages_[4] = std::make_unique<PtuDriverStage>(channels_, components_.ptu, source_wait_);
}

Pipeline::~Pipeline() { stop_threads(); }

std::array<Stage*, Pipeline::kStages> Pipeline::stages() {
  std::array<Stage*, kStages> out{};
  for (std::size_t i = 0; i < kStages; ++i) out[i] = stages_[i].get();
  return out;
}

void Pipeline::start_threads() {
  if (threaded_) return;
  channels_.release_sides();  // the stages may have stepped on this thread (lockstep) before
  channels_.silence_bells(false);
  silenced_ = false;
  source_wait_ = kSourceWait;
  for (std::size_t i = 0; i < kStages; ++i) {
    workers_[i] = std::make_unique<Worker>(*stages_[i], clock_);
    workers_[i]->start();
  }
  threaded_ = true;
}

void Pipeline::stop_threads() {
  if (!threaded_) return;
  for (auto& w : workers_) w->request_stop();
  channels_.idle_bell.ring();
  for (auto& w : workers_) w->join();
  threaded_ = false;
  source_wait_ = std::chrono::milliseconds(0);
}

void Pipeline::step_all(Nanos now) {
  if (!silenced_) {
    channels_.silence_bells(true);
    silenced_ = true;
  }
  for (auto& s : stages_) s->step(now);
}

void Pipeline::send_home(Nanos now, Clock& steady) {
  PtuCommand home;
  home.kind = PtuCommand::Kind::kHome;
  if (!channels_.ptu_commands.try_push(home)) return;
  if (!threaded_) {
    step_all(now);
    return;
  }
  channels_.ptu_bell.ring();
  // It is one short line.
  for (int i = 0; i < 20 && channels_.ptu_commands.size_approx() > 0; ++i)
    steady.sleep_until(steady.now() + std::chrono::milliseconds(10));
}

}  // namespace eyecontact
