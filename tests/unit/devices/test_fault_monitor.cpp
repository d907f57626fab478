// FaultMonitor (issue 9): device health snapshots in, `fault` and `hold` records and the FSM's
// hold out, on a virtual timeline of 30 Hz ticks. DeviceHealth's counting rules too.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "eyecontact/devices/fault_monitor.hpp"
#include "test_support/memory_sink.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr Nanos kTick = 33'333'333ns;

class Rig {
 public:
  Rig(FaultMonitorParams p = {}) : monitor(p, sink) {
    monitor.watch(WatchedDevice::kLaser);
    monitor.watch(WatchedDevice::kPtu);
  }
  void tick() {
    std::array<HealthSnapshot, kWatchedDevices> s{};
    s[0] = laser.snapshot();
    s[1] = ptu.snapshot();
    monitor.tick(now, s);
    now += kTick;
  }
  void run_for(Nanos d) {
    const Nanos end = now + d;
    while (now < end) tick();
  }
  std::vector<json> records(const std::string& type) const {
    std::vector<json> out;
    for (const auto& l : sink.lines) {
      json j = json::parse(l);
      if (j["type"] == type) out.push_back(j);
    }
    return out;
  }

  test_support::MemorySink sink;
  FaultMonitor monitor;
  DeviceHealth laser, ptu;
  Nanos now{0};
};

TEST(DeviceHealth, CountsAFailureOnceHoweverOftenTheRetryFails) {
  DeviceHealth h;
  EXPECT_FALSE(h.snapshot().up);
  h.up();
  h.down(DeviceFault::kUnplugged);
  h.down(DeviceFault::kOpenFailed);  // the reopen attempts while the node is gone
  h.down(DeviceFault::kOpenFailed);
  HealthSnapshot s = h.snapshot();
  EXPECT_FALSE(s.up);
  EXPECT_EQ(s.downs, 1u);
  EXPECT_EQ(s.last, DeviceFault::kUnplugged) << "why it went down, not why the retries failed";
  h.up();
  h.down(DeviceFault::kSilent);
  s = h.snapshot();
  EXPECT_EQ(s.downs, 2u);
  EXPECT_EQ(s.last, DeviceFault::kSilent);
  h.garbage(3);
  EXPECT_EQ(h.snapshot().garbage, 3u);
}

TEST(DeviceHealth, ABusyPortIsCountedOnceMoreDuringAnOutage) {
  DeviceHealth h;
  h.up();
  h.down(DeviceFault::kUnplugged);
  h.down(DeviceFault::kOpenFailed);
  h.down(DeviceFault::kBusy);  // the node is back, but another process owns it
  h.down(DeviceFault::kBusy);  // and still does at the next retry
  h.down(DeviceFault::kOpenFailed);
  HealthSnapshot s = h.snapshot();
  EXPECT_EQ(s.downs, 1u) << "one outage";
  EXPECT_EQ(s.last, DeviceFault::kUnplugged);
  EXPECT_EQ(s.busy, 1u) << "in which the port was found busy, once";
  h.up();
  h.down(DeviceFault::kBusy);
  h.down(DeviceFault::kBusy);
  s = h.snapshot();
  EXPECT_EQ(s.downs, 2u) << "a new outage that starts busy is one failure";
  EXPECT_EQ(s.last, DeviceFault::kBusy);
  EXPECT_EQ(s.busy, 2u);
}

TEST(FaultMonitor, ComingUpHoldsWithoutRecords) {
  Rig r;
  r.run_for(1s);
  EXPECT_TRUE(r.monitor.held());
  r.laser.up();
  r.run_for(100ms);
  EXPECT_TRUE(r.monitor.held()) << "the PTU is not up yet";
  r.ptu.up();
  r.tick();
  EXPECT_FALSE(r.monitor.held());
  EXPECT_TRUE(r.sink.lines.empty()) << "nothing went wrong";
}

TEST(FaultMonitor, AFailureAndItsRecoveryAreTwoRecordsAndAHold) {
  Rig r;
  r.laser.up();
  r.ptu.up();
  r.run_for(1s);
  ASSERT_FALSE(r.monitor.held());
  r.laser.down(DeviceFault::kUnplugged);
  r.tick();
  const Nanos down_at = r.now - kTick;
  EXPECT_TRUE(r.monitor.held());
  r.run_for(2s);
  r.laser.up();
  r.tick();
  const Nanos up_at = r.now - kTick;
  EXPECT_TRUE(r.monitor.held()) << "settling";
  r.run_for(400ms);
  EXPECT_TRUE(r.monitor.held());
  r.run_for(200ms);
  EXPECT_FALSE(r.monitor.held()) << "0.5 s after the recovery";

  const auto f = r.records("fault");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0]["device"], "laser");
  EXPECT_EQ(f[0]["what"], "unplugged");
  EXPECT_EQ(f[0]["recovered"], false);
  EXPECT_DOUBLE_EQ(f[0]["t"].get<double>(), std::round(to_seconds(down_at) * 1e6) / 1e6);
  EXPECT_EQ(f[1]["recovered"], true);
  EXPECT_EQ(f[1]["what"], "unplugged");
  EXPECT_NEAR(f[1]["down_s"].get<double>(), to_seconds(up_at - down_at), 1e-3);
  const auto h = r.records("hold");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0]["phase"], "start");
  EXPECT_EQ(h[0]["devices"], json::array({"laser"}));
  EXPECT_EQ(h[1]["phase"], "end");
  EXPECT_NEAR(h[1]["held_s"].get<double>(), to_seconds(up_at - down_at) + 0.5, 0.04);
  EXPECT_EQ(r.monitor.faults(), 1u) << "the recovery is not a second fault";
  EXPECT_FALSE(r.monitor.ptu_fault_now());
}

TEST(FaultMonitor, ABusyPortDuringAnOutageIsAFaultOfItsOwnWithItsRecovery) {
  Rig r;
  r.laser.up();
  r.ptu.up();
  r.run_for(1s);
  r.ptu.down(DeviceFault::kUnplugged);
  r.tick();
  const Nanos down_at = r.now - kTick;
  r.ptu.down(DeviceFault::kOpenFailed);
  r.run_for(300ms);
  r.ptu.down(DeviceFault::kBusy);
  r.tick();
  const Nanos busy_at = r.now - kTick;
  r.ptu.down(DeviceFault::kBusy);
  r.run_for(1s);
  EXPECT_TRUE(r.monitor.held());
  r.ptu.up();
  r.tick();
  const Nanos up_at = r.now - kTick;
  const auto f = r.records("fault");
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0]["what"], "unplugged");
  EXPECT_EQ(f[0]["recovered"], false);
  EXPECT_EQ(f[1]["what"], "busy");
  EXPECT_EQ(f[1]["device"], "ptu");
  EXPECT_EQ(f[1]["recovered"], false);
  EXPECT_DOUBLE_EQ(f[1]["t"].get<double>(), std::round(to_seconds(busy_at) * 1e6) / 1e6);
  EXPECT_EQ(f[2]["what"], "unplugged");
  EXPECT_EQ(f[2]["recovered"], true);
  EXPECT_NEAR(f[2]["down_s"].get<double>(), to_seconds(up_at - down_at), 1e-3);
  EXPECT_EQ(f[3]["what"], "busy");
  EXPECT_EQ(f[3]["recovered"], true);
  EXPECT_NEAR(f[3]["down_s"].get<double>(), to_seconds(up_at - busy_at), 1e-3);
  EXPECT_EQ(r.monitor.faults(), 2u);
}

TEST(FaultMonitor, AnOutageThatTurnsBusyBetweenTwoTicksIsBothFaults) {
  Rig r;
  r.laser.up();
  r.ptu.up();
  r.tick();
  r.laser.down(DeviceFault::kIoError);
  r.laser.down(DeviceFault::kBusy);  // the reopen, before the loop looked
  r.tick();
  auto f = r.records("fault");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0]["what"], "io_error");
  EXPECT_EQ(f[1]["what"], "busy");
  // An outage that begins busy is one fault, not two.
  r.laser.up();
  r.tick();
  r.sink.lines.clear();
  r.laser.down(DeviceFault::kBusy);
  r.tick();
  f = r.records("fault");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0]["what"], "busy");
  r.laser.up();
  r.tick();
  f = r.records("fault");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1]["what"], "busy");
  EXPECT_EQ(f[1]["recovered"], true);
}

TEST(FaultMonitor, AFailureBetweenTwoTicksIsStillRecorded) {
  Rig r;
  r.laser.up();
  r.ptu.up();
  r.tick();
  r.ptu.down(DeviceFault::kSilent);
  r.ptu.up();  // back before the loop looked
  r.tick();
  const auto f = r.records("fault");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0]["what"], "silent");
  EXPECT_EQ(f[0]["recovered"], false);
  EXPECT_EQ(f[1]["recovered"], true);
  EXPECT_DOUBLE_EQ(f[1]["down_s"].get<double>(), 0.0);
  EXPECT_TRUE(r.monitor.ptu_fault_now()) << "the loop halts the PTU";
  EXPECT_TRUE(r.monitor.held());
  r.tick();
  EXPECT_FALSE(r.monitor.ptu_fault_now()) << "only in the tick it was seen";
}

TEST(FaultMonitor, GarbageIsReportedAtMostOncePerSecondWithItsCount) {
  Rig r;
  r.laser.up();
  r.ptu.up();
  r.tick();
  for (int i = 0; i < 60; ++i) {  // 2 s of garbage, 2 items per tick
    r.laser.garbage(2);
    r.tick();
  }
  r.run_for(2s);
  const auto f = r.records("fault");
  ASSERT_GE(f.size(), 2u);
  ASSERT_LE(f.size(), 3u);
  std::uint64_t total = 0;
  for (const auto& e : f) {
    EXPECT_EQ(e["what"], "garbage");
    EXPECT_EQ(e["recovered"], true);
    total += e["count"].get<std::uint64_t>();
  }
  EXPECT_EQ(total, 120u) << "every item counted once";
  EXPECT_EQ(f[0]["count"], 2u) << "the first garbage is reported at once";
  EXPECT_FALSE(r.monitor.held()) << "held 0.5 s after the last garbage only";
  EXPECT_EQ(r.records("hold").size(), 2u);
  EXPECT_EQ(r.monitor.faults(), f.size()) << "each garbage report is a fault";
}

TEST(FaultMonitor, SettleZeroHoldsOnlyWhileDown) {
  FaultMonitorParams p;
  p.settle_s = 0.0;
  Rig r(p);
  r.laser.up();
  r.ptu.up();
  r.tick();
  r.laser.garbage();
  r.tick();
  EXPECT_FALSE(r.monitor.held());
  EXPECT_EQ(r.records("fault").size(), 1u);
  r.laser.down(DeviceFault::kIoError);
  r.tick();
  EXPECT_TRUE(r.monitor.held());
  r.laser.up();
  r.tick();
  EXPECT_FALSE(r.monitor.held());
}

TEST(FaultMonitor, AnAbsentDeviceIsAFault) {
  Rig r;
  r.laser.up();
  r.ptu.down(DeviceFault::kOpenFailed);  // never worked: the node is not there
  r.run_for(1s);
  EXPECT_TRUE(r.monitor.held());
  const auto f = r.records("fault");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0]["device"], "ptu");
  EXPECT_EQ(f[0]["what"], "open_failed");
  EXPECT_EQ(r.records("hold").size(), 1u);
}

TEST(FaultMonitor, UnwatchedDevicesDoNotHold) {
  test_support::MemorySink sink;
  FaultMonitor m({}, sink);
  std::array<HealthSnapshot, kWatchedDevices> s{};
  m.tick(Nanos{0}, s);
  EXPECT_FALSE(m.held());
  EXPECT_FALSE(m.watching(WatchedDevice::kCamera));
}

}  // namespace
}  // namespace eyecontact
