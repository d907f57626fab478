// The 30 Hz tick must not touch the heap (brief: "no heap allocation and no blocking in the
// tick"). This binary replaces the global operator new to count allocations made by the test
// thread while counting is armed, then runs thousands of daemon ticks in lockstep.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "test_support/counting_new.hpp"

#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/record_writer.hpp"
#include "eyecontact/devices/device_health.hpp"
#include "eyecontact/runtime/daemon_tick.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/session.hpp"
#include "eyecontact/runtime/systemd_notify.hpp"
#include "eyecontact/runtime/tick_loop.hpp"

using eyecontact::test_support::g_allocations;
using eyecontact::test_support::t_counting;

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

// Arms the counter for the ticks after the first (start-up may allocate: queues, loggers).
class CountingTick final : public TickBody {
 public:
  explicit CountingTick(TickBody& inner) : inner_(inner) {}
  void read(Nanos now) override {
    t_counting = ticks_ > 0;
    inner_.read(now);
  }
  void update(Nanos now) override { inner_.update(now); }
  void write(Nanos now) override {
    inner_.write(now);
    t_counting = false;
    ++ticks_;
  }
  bool done() const override { return inner_.done(); }

 private:
  TickBody& inner_;
  std::uint64_t ticks_ = 0;
};

TEST(NoAlloc, TheDaemonTickNeverAllocates) {
  logging::init({"info", "", ""});
  VirtualClock clock;
  RecordWriter records({"/dev/null", 4096, 1s}, clock, clock.now());
  records.start();
  Pipeline pipeline(QueueConfig{}, Components{}, clock);
  SessionInfo info;
  info.duration = 300s;  // 9000 ticks, 30 loop_stats records and progress lines
  Session session(info, pipeline.channels(), records, clock.now());
  TickLoop loop(clock, {from_seconds(1.0 / 30), 5s});
  SystemdNotifier notifier;
  DaemonTick tick(session, pipeline, loop, notifier, records, /*lockstep=*/true);
  CountingTick counting(tick);
  std::atomic<bool> stop{false};
  g_allocations = 0;
  const auto ticks = loop.run(counting, stop);
  records.stop();
  EXPECT_GE(ticks, 9000u);
  EXPECT_EQ(g_allocations.load(), 0u);
  EXPECT_GE(records.stats().written, 29u);  // loop_stats at t = 10, 20 … 290 s were made
  logging::shutdown();
}

// The fault paths on the tick: a laser that is pulled and comes back, a PTU that sends garbage,
// over and over. The monitor reads the drivers' health, writes `fault` and `hold` records and
// holds, all without the heap. (The drivers' side runs between ticks here, as on its threads.)
class FaultyDevices final : public TickBody {
 public:
  FaultyDevices(TickBody& inner, DeviceHealth& laser, DeviceHealth& ptu)
      : inner_(inner), laser_(laser), ptu_(ptu) {}
  void read(Nanos now) override { inner_.read(now); }
  void update(Nanos now) override { inner_.update(now); }
  void write(Nanos now) override {
    inner_.write(now);
    const std::uint64_t phase = ticks_++ % 300;  // every 10 s
    if (phase == 0) { laser_.up(); ptu_.up(); }
    if (phase == 60) laser_.down(DeviceFault::kUnplugged);
    if (phase == 120) laser_.up();
    if (phase >= 150 && phase < 180) ptu_.garbage(2);
  }
  bool done() const override { return inner_.done(); }

 private:
  TickBody& inner_;
  DeviceHealth& laser_;
  DeviceHealth& ptu_;
  std::uint64_t ticks_ = 0;
};

TEST(NoAlloc, FaultRecordsAndHoldsNeverAllocate) {
  logging::init({"info", "", ""});
  VirtualClock clock;
  RecordWriter records({"/dev/null", 4096, 1s}, clock, clock.now());
  records.start();
  Pipeline pipeline(QueueConfig{}, Components{}, clock);
  SessionInfo info;
  info.duration = 120s;  // 12 outages and 12 garbage bursts
  Session session(info, pipeline.channels(), records, clock.now());
  DeviceHealth laser;
  DeviceHealth ptu;
  session.watch({&laser, &ptu, nullptr, nullptr}, FaultMonitorParams{});
  TickLoop loop(clock, {from_seconds(1.0 / 30), 5s});
  SystemdNotifier notifier;
  DaemonTick tick(session, pipeline, loop, notifier, records, /*lockstep=*/true);
  FaultyDevices faulty(tick, laser, ptu);
  CountingTick counting(faulty);
  std::atomic<bool> stop{false};
  g_allocations = 0;
  const auto ticks = loop.run(counting, stop);
  records.stop();
  EXPECT_GE(ticks, 3600u);
  EXPECT_EQ(g_allocations.load(), 0u);
  ASSERT_NE(session.faults(), nullptr);
  // 12 outages, and 12 bursts of 1 s of garbage (one or two reports each).
  EXPECT_GE(session.faults()->faults(), 24u);
  EXPECT_LE(session.faults()->faults(), 36u);
  EXPECT_GE(session.faults()->holds(), 24u);
  logging::shutdown();
}

}  // namespace
}  // namespace eyecontact
