#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/runtime/pipeline.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

// Test components: a laser that produces numbered scans, a tracker that reports one body at
// x = scan number, an SRM that counts what it saw, a PTU that echoes commands as state.
class CountingLaser final : public LaserSource {
 public:
  explicit CountingLaser(std::uint32_t limit) : limit_(limit) {}
  bool read(LaserScan& out, std::chrono::milliseconds) override {
    if (seq_ >= limit_) return false;
    out.seq = ++seq_;
    out.count = 1;
    return true;
  }
  std::atomic<std::uint32_t> seq_{0};

 private:
  std::uint32_t limit_;
};

class EchoTracker final : public BodyTracker {
 public:
  void update(const LaserScan& scan, BodySet& out) override {
    out.count = 1;
    out.bodies[0].id = 1;
    out.bodies[0].pose.x_m = scan.seq;
    updates_after_hint.push_back(hinted);
    hinted = false;
  }
  void set_heading_hint(double yaw_rad, double confidence) override {
    hint_yaw = yaw_rad;
    hint_confidence = confidence;
    hinted = true;
  }
  double hint_yaw = 0.0, hint_confidence = 0.0;
  bool hinted = false;
  std::vector<bool> updates_after_hint;
};

// One head observation per read, visible or not as scripted.
class ScriptedHeads final : public HeadSource {
 public:
  bool read(HeadObservation& out, std::chrono::milliseconds) override {
    if (next_ >= visible.size()) return false;
    out = HeadObservation{};
    out.visible = visible[next_];
    out.yaw_rad = 0.1 * static_cast<double>(next_);
    out.confidence = 0.9;
    ++next_;
    return true;
  }
  std::vector<bool> visible;

 private:
  std::size_t next_ = 0;
};

class CountingSrm final : public SituationRecognizer {
 public:
  void on_bodies(const BodySet& b) override { last_x = b.bodies[0].pose.x_m; ++bodies; }
  void on_head(const HeadObservation&) override { ++heads; }
  SituationEstimate estimate(Nanos now) override {
    SituationEstimate e;
    e.stamp = now;
    e.alpha_rad = last_x;
    return e;
  }
  double last_x = 0;
  int bodies = 0, heads = 0;
};

class EchoPtu final : public PanTiltUnit {
 public:
  void command(const PtuCommand& c) override { last_ = c; fresh_ = true; }
  bool poll(PtuState& out, std::chrono::milliseconds timeout) override {
    if (!fresh_) {
      std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(2)));
      return false;
    }
    fresh_ = false;
    out.connected = true;
    out.pan_rad = last_.pan_rad;
    out.last_seq = last_.seq;
    return true;
  }

 private:
  PtuCommand last_;
  bool fresh_ = false;
};

class ThrowingLaser final : public LaserSource {
 public:
  bool read(LaserScan&, std::chrono::milliseconds) override {
    ++calls;
    throw std::runtime_error("cable pulled");
  }
  std::atomic<int> calls{0};
};

TEST(Pipeline, ThreadsCarryDataFromLaserToLoopAndStopCleanly) {
  SteadyClock clock;
  CountingLaser laser(200);
  EchoTracker tracker;
  CountingSrm srm;
  EchoPtu ptu;
  QueueConfig q;
  q.scans = 256;  // large enough that no scan is dropped in this test
  q.bodies = 256;
  Pipeline p(q, Components{&laser, &tracker, nullptr, &srm, &ptu}, clock);
  p.start_threads();
  EXPECT_TRUE(p.threaded());

  Channels& ch = p.channels();
  PtuCommand cmd;
  cmd.kind = PtuCommand::Kind::kMoveTo;
  cmd.seq = 7;
  cmd.pan_rad = 0.5;
  ASSERT_TRUE(ch.ptu_commands.try_push(cmd));
  ch.ptu_bell.ring();

  BodySet bodies;
  SituationEstimate sit;
  PtuState state;
  double last_body_x = 0, last_alpha = 0;
  bool got_state = false;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline &&
         (last_body_x < 200 || last_alpha < 200 || !got_state)) {
    if (ch.bodies.take(bodies)) last_body_x = bodies.bodies[0].pose.x_m;
    if (ch.situation.take(sit)) last_alpha = sit.alpha_rad;
    if (ch.ptu_state.take(state)) got_state = true;
    std::this_thread::sleep_for(1ms);
  }
  p.stop_threads();
  EXPECT_FALSE(p.threaded());
  EXPECT_EQ(last_body_x, 200.0);
  EXPECT_EQ(last_alpha, 200.0);
  ASSERT_TRUE(got_state);
  EXPECT_EQ(state.last_seq, 7u);
  EXPECT_DOUBLE_EQ(state.pan_rad, 0.5);
  EXPECT_EQ(srm.bodies, 200);
  EXPECT_EQ(ch.scans.dropped(), 0u);
  EXPECT_EQ(p.worker(0)->items(), 200u);  // laser-capture handled every scan
}

TEST(Pipeline, TheFacesYawReachesTheBodyTrackerWhileTheFaceIsSeen) {
  // Lockstep: each step_all() moves one scan and one head observation through. The tracker gets
  // the head's yaw as its front/back hint before the update of the same tick, and only when the
  // face is visible.
  SteadyClock clock;
  CountingLaser laser(4);
  EchoTracker tracker;
  ScriptedHeads heads;
  heads.visible = {true, false, true, false};
  Pipeline p(QueueConfig{}, Components{&laser, &tracker, &heads, nullptr, nullptr}, clock);
  for (int k = 0; k < 4; ++k) p.step_all(Nanos{k});
  ASSERT_EQ(tracker.updates_after_hint.size(), 4u);
  EXPECT_EQ(tracker.updates_after_hint, (std::vector<bool>{true, false, true, false}));
  EXPECT_DOUBLE_EQ(tracker.hint_yaw, 0.2);  // the third observation's
  EXPECT_DOUBLE_EQ(tracker.hint_confidence, 0.9);
}

TEST(Pipeline, StopIsPromptEvenWhenEveryThreadIsIdle) {
  SteadyClock clock;
  Pipeline p(QueueConfig{}, Components{}, clock);
  p.start_threads();
  // Every worker idle: it has stepped (found nothing) and come back from a wait on its bell at
  // least once, so it is in its idle cycle, sleeping on the bell.
  const auto all_idle = [&] {
    for (std::size_t i = 0; i < Pipeline::kStages; ++i)
      if (p.worker(i)->steps() < 2) return false;
    return true;
  };
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (!all_idle() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(1ms);
  ASSERT_TRUE(all_idle()) << "the workers did not go idle within 10 s";
  for (std::size_t i = 0; i < Pipeline::kStages; ++i) EXPECT_EQ(p.worker(i)->items(), 0u);
  const auto t0 = std::chrono::steady_clock::now();
  p.stop_threads();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);
}

TEST(Pipeline, AFailingDeviceIsCountedAndSurvived) {
  SteadyClock clock;
  ThrowingLaser laser;
  Pipeline p(QueueConfig{}, Components{&laser, nullptr, nullptr, nullptr, nullptr}, clock);
  p.start_threads();
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (p.worker(0)->failures() < 2 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(5ms);
  p.stop_threads();
  EXPECT_GE(p.worker(0)->failures(), 2u);  // it kept trying after the first failure
  EXPECT_GE(laser.calls.load(), 2);
}

TEST(Pipeline, LockstepMovesAScanThroughEveryStageInOneStep) {
  VirtualClock clock;
  CountingLaser laser(3);
  EchoTracker tracker;
  CountingSrm srm;
  Pipeline p(QueueConfig{}, Components{&laser, &tracker, nullptr, &srm, nullptr}, clock);
  Channels& ch = p.channels();
  SituationEstimate sit;
  for (int i = 1; i <= 3; ++i) {
    clock.advance_by(33'333'333ns);
    p.step_all(clock.now());
    ASSERT_TRUE(ch.situation.take(sit));
    EXPECT_EQ(sit.alpha_rad, i);  // scan i reached the SRM in the same step
  }
  // One SRM estimate (one debounce frame) per loop frame, with or without new input.
  p.step_all(clock.now());
  EXPECT_FALSE(ch.situation.take(sit));  // same frame: no second estimate
  clock.advance_by(33'333'333ns);
  p.step_all(clock.now());
  ASSERT_TRUE(ch.situation.take(sit));  // next frame, no more scans: still a frame
  EXPECT_EQ(sit.alpha_rad, 3);
}

TEST(Pipeline, LockstepSilencesTheBellsAndThreadsRingThemAgain) {
  // In lockstep nobody sleeps on a bell: a ring is no eventfd write (the fast simulation rang
  // ≈ 6000 a session). Once threads run, a ring wakes its worker again.
  VirtualClock clock;
  CountingLaser laser(1);
  Pipeline p(QueueConfig{}, Components{&laser, nullptr, nullptr, nullptr, nullptr}, clock);
  Channels& ch = p.channels();
  ch.ptu_bell.ring();
  EXPECT_TRUE(ch.ptu_bell.wait(0ms)) << "a bell rings before lockstep";
  p.step_all(clock.now());
  for (Doorbell* b : {&ch.particle_filter_bell, &ch.srm_bell, &ch.ptu_bell, &ch.idle_bell}) {
    b->ring();
    EXPECT_FALSE(b->wait(0ms)) << "a silenced bell rang";
  }
  p.start_threads();
  p.stop_threads();  // rings every bell; a silenced one would leave a worker asleep for 100 ms
  ch.srm_bell.ring();
  EXPECT_TRUE(ch.srm_bell.wait(0ms)) << "start_threads() did not unsilence the bells";
}

}  // namespace
}  // namespace eyecontact
