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

// The daemon's tick in lockstep on a virtual clock, records to /dev/null, no behaviour shell.
struct LockstepDaemon {
  explicit LockstepDaemon(std::chrono::seconds duration)
      : records({"/dev/null", 4096, 1s}, clock, clock.now()),
        pipeline(QueueConfig{}, Components{}, clock),
        session(info_for(duration), pipeline.channels(), records, clock.now()),
        loop(clock, {from_seconds(1.0 / 30), 5s}),
        tick(session, pipeline, loop, notifier, records, /*lockstep=*/true) {
    records.start();
  }
  static SessionInfo info_for(std::chrono::seconds duration) {
    SessionInfo info;
    info.duration = duration;
    return info;
  }
  // Runs every tick through `body` (which wraps `tick`) with the counter armed; returns ticks.
  std::uint64_t run(TickBody& body) {
    CountingTick counting(body);
    std::atomic<bool> stop{false};
    g_allocations = 0;
    const auto ticks = loop.run(counting, stop);
    records.stop();
    return ticks;
  }

  VirtualClock clock;
  RecordWriter records;
  Pipeline pipeline;
  Session session;
  TickLoop loop;
  SystemdNotifier notifier;
  DaemonTick tick;
};

TEST(NoAlloc, TheDaemonTickNeverAllocates) {
  logging::init({"info", "", ""});
  LockstepDaemon d(300s);  // 9000 ticks, 30 loop_stats records and progress lines
  EXPECT_GE(d.run(d.tick), 9000u);
  EXPECT_EQ(g_allocations.load(), 0u);
  EXPECT_GE(d.records.stats().written, 29u);  // loop_stats at t = 10, 20 … 290 s were made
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
    if (phase == 0) {
      laser_.up();
      ptu_.up();
    }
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
  LockstepDaemon d(120s);  // 12 outages and 12 garbage bursts
  DeviceHealth laser;
  DeviceHealth ptu;
  d.session.watch({&laser, &ptu, nullptr, nullptr}, FaultMonitorParams{});
  FaultyDevices faulty(d.tick, laser, ptu);
  EXPECT_GE(d.run(faulty), 3600u);
  EXPECT_EQ(g_allocations.load(), 0u);
  ASSERT_NE(d.session.faults(), nullptr);
  // 12 outages, and 12 bursts of 1 s of garbage (one or two reports each).
  EXPECT_GE(d.session.faults()->faults(), 24u);
  EXPECT_LE(d.session.faults()->faults(), 36u);
  EXPECT_GE(d.session.faults()->holds(), 24u);
  logging::shutdown();
}

}  // namespace
}  // namespace eyecontact
