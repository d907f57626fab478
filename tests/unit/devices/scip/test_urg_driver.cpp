// UrgDriver against UrgEmulator over real pseudo-terminals (no mocked transport): bring-up from
// every start state the field reports (docs/protocols.md A3, Part C #1), scans carrying the scene's
// ranges, every injected fault counted and survived, reconnects after silence and unplug within
// the backoff bound, the 24-bit timer wrap, and the raw capture.

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "test_support/log_capture.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::scip {
namespace {

using namespace std::chrono_literals;

RoomSceneConfig test_scene() {
  RoomSceneConfig c;
  c.width_m = 5.0;
  c.depth_m = 4.0;
  c.ellipses.push_back({1.5, 0.3, deg_to_rad(30.0), 0.25, 0.15});
  c.ellipses.push_back({2.0, -1.0, deg_to_rad(-60.0), 0.22, 0.14});
  return c;
}

// Every delivered scan must be exactly what the scene shows (no corrupted scan gets through).
void expect_scene_ranges(const RoomScene& scene, const LaserScan& scan) {
  ASSERT_EQ(scan.first_step, kUrg04lxFirstMeasuredStep);
  ASSERT_EQ(scan.count, kUrg04lxMeasuredSteps);
  int mismatches = 0;
  for (int i = 0; i < scan.count; ++i) {
    if (scan.ranges_mm[static_cast<std::size_t>(i)] != scene.step_range_mm(scan.first_step + i))
      ++mismatches;
  }
  EXPECT_EQ(mismatches, 0) << "scan " << scan.seq;
}

// The real pty link, except that drain_input() keeps what is buffered: on a real line bytes
// still sit in the UART/USB FIFO after a flush, so scan blocks arrive after QT (A9).
class NoDrainLink final : public serial::Link {
 public:
  explicit NoDrainLink(std::unique_ptr<serial::Link> inner) : inner_(std::move(inner)) {}
  bool open() override { return inner_->open(); }
  void close() override { inner_->close(); }
  bool is_open() const override { return inner_->is_open(); }
  serial::ReadResult read(std::span<char> b, std::chrono::milliseconds t) override {
    return inner_->read(b, t);
  }
  bool write(std::string_view b, std::chrono::milliseconds t) override {
    return inner_->write(b, t);
  }
  void drain_input() override {}
  bool set_baud(unsigned baud) override { return inner_->set_baud(baud); }
  const std::string& error() const override { return inner_->error(); }
  std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<serial::Link> inner_;
};

class UrgDriverPty : public ::testing::Test {
 protected:
  void SetUp() override { path_ = dir_.path() + "/laser"; }

  void start_emulator(UrgEmulatorConfig cfg = {}) {
    cfg.link_path = path_;
    emulator_ = std::make_unique<UrgEmulator>(cfg, scene_, clock_);
    emulator_->start();
  }
  std::unique_ptr<UrgDriver> make_driver(UrgDriverConfig cfg = {}) {
    return std::make_unique<UrgDriver>(serial::make_serial_link(path_, 19200), clock_, cfg);
  }
  // Reads n scans, each within `each`; checks every one against the scene.
  int read_scans(UrgDriver& d, int n, std::chrono::milliseconds each, LaserScan* last = nullptr) {
    int got = 0;
    LaserScan scan;
    for (int i = 0; i < n; ++i) {
      if (!d.read(scan, each)) break;
      expect_scene_ranges(scene_, scan);
      ++got;
      if (last) *last = scan;
    }
    return got;
  }
  // Sends raw requests to the emulator (to put it into a state before the driver connects) and
  // keeps the line open until `reached` holds for the emulator's stats (it has read the request
  // and answered it, say), or `timeout` passes; false on timeout.
  template <class Pred>
  bool raw_send(std::string_view bytes, Pred reached, std::chrono::milliseconds timeout = 5s) {
    auto link = serial::make_serial_link(path_, 19200);
    EXPECT_TRUE(link->open()) << link->error();
    EXPECT_TRUE(link->write(bytes, 1s));
    const bool ok = wait_until([&] { return reached(emulator_->stats()); }, timeout);
    link->close();
    return ok;
  }
  // Polls `cond` every few ms until it holds or `timeout` passes.
  template <class Cond>
  bool wait_until(Cond cond, std::chrono::milliseconds timeout) {
    const Nanos deadline = clock_.now() + timeout;
    while (!cond()) {
      if (clock_.now() >= deadline) return false;
      clock_.sleep_until(clock_.now() + 2ms);
    }
    return true;
  }

  test_support::TempDir dir_;
  std::string path_;
  SteadyClock clock_;
  RoomScene scene_{test_scene()};
  std::unique_ptr<UrgEmulator> emulator_;
};

TEST_F(UrgDriverPty, BringsUpASensorInScip11AndDeliversTheScene) {
  start_emulator();  // boots in SCIP 1.1, as the URG-04LX does (A5)
  auto d = make_driver();
  LaserScan last;
  ASSERT_EQ(read_scans(*d, 5, 3s, &last), 5) << d->last_error();
  const auto s = d->stats();
  EXPECT_EQ(s.scip11_switches, 1u);
  EXPECT_EQ(s.connects, 1u);
  EXPECT_EQ(s.connect_failures, 0u);
  EXPECT_EQ(last.seq, 4u);
  ASSERT_TRUE(d->params());
  EXPECT_EQ(d->params()->amin, 44);
  EXPECT_EQ(d->params()->amax, 725);
  EXPECT_EQ(d->params()->scan_rpm, 600);
  ASSERT_TRUE(d->version());
  EXPECT_EQ(d->version()->serial, "H0614967");
  ASSERT_TRUE(d->sensor_state());
  EXPECT_TRUE(d->calibrated_offset().has_value());  // TM0/TM1/TM2 ran
  EXPECT_TRUE(d->connected());
  // The stamp is when the revolution passed step 0: before we got the bytes, by about one
  // revolution plus the transport (A7).
  EXPECT_GT(s.last_receive_delay_us, 0);
  EXPECT_LT(s.last_receive_delay_us, 250'000);
  const Nanos age = clock_.now() - last.stamp;
  EXPECT_GT(age, 0ns);
  EXPECT_LT(age, 1s);
  std::printf("[ figures ] receive delay after stamp: %.1f ms; TM offset vs scan offset: %.1f ms\n",
              static_cast<double>(s.last_receive_delay_us) / 1000.0,
              to_seconds(*d->clock_offset() - *d->calibrated_offset()) * 1000.0);
}

TEST_F(UrgDriverPty, StampsAreSpacedByTheScanPeriodAndMatchTheSensorClock) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  const Nanos before_boot = clock_.now();
  start_emulator(cfg);
  const Nanos after_boot = clock_.now();
  auto d = make_driver();
  LaserScan scan;
  Nanos prev{0};
  std::uint32_t prev_ms = 0;
  for (int i = 0; i < 14; ++i) {
    ASSERT_TRUE(d->read(scan, 2s)) << d->last_error();
    if (i > 0) {
      EXPECT_EQ(scan.sensor_ms - prev_ms, 100u);  // the model's timer: exactly one period
      EXPECT_NEAR(to_seconds(scan.stamp - prev), 0.1, 0.02);
    }
    prev = scan.stamp;
    prev_ms = scan.sensor_ms;
  }
  EXPECT_EQ(d->stats().scip11_switches, 0u);
  // The fixed delay is learnt against TM at the first scan: the stamp is the instant the model's
  // mirror passed step 0 (boot + timer), within the TM round trip and the boot uncertainty.
  const Nanos truth = before_boot + std::chrono::milliseconds(scan.sensor_ms);
  EXPECT_LT(std::chrono::abs(scan.stamp - truth), (after_boot - before_boot) + 5ms)
      << to_seconds(scan.stamp - truth);
  EXPECT_GT(d->stats().clock_bias_us, 0);
  std::printf("[ figures ] stamp error %.2f ms, learnt fixed delay %.1f ms\n",
              to_seconds(scan.stamp - truth) * 1000.0,
              static_cast<double>(d->stats().clock_bias_us) / 1000.0);
}

TEST_F(UrgDriverPty, LeavesTimeAdjustModeWithTm2) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  start_emulator(cfg);
  // Someone left the sensor in TM adjust mode (A3: QT → 0E): the request read and answered.
  const auto before = emulator_->stats();
  ASSERT_TRUE(raw_send("TM0\n", [&](const UrgEmulator::Stats& e) {
    return e.model.requests > before.model.requests && e.time_adjust_mode;
  }));
  auto d = make_driver();
  EXPECT_EQ(read_scans(*d, 3, 3s), 3) << d->last_error();
  EXPECT_EQ(d->stats().tm_mode_exits, 1u);
  EXPECT_EQ(d->stats().connects, 1u);
}

TEST_F(UrgDriverPty, StopsASensorThatIsStillStreaming) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  start_emulator(cfg);
  // A previous run left an unlimited MD stream going; its blocks are still in the line when we
  // open it (A9: QT, read up to 3 blocks looking for its reply, QT again).
  ASSERT_TRUE(raw_send("MD0044072500000\n",
                       [](const UrgEmulator::Stats& e) { return e.model.scan_blocks >= 3; }));
  ASSERT_GE(emulator_->stats().model.scan_blocks, 3u);
  ASSERT_TRUE(emulator_->stats().streaming);
  UrgDriver d(std::make_unique<NoDrainLink>(serial::make_serial_link(path_, 19200)), clock_);
  LaserScan scan;
  ASSERT_TRUE(d.read(scan, 3s)) << d.last_error();
  expect_scene_ranges(scene_, scan);
  const auto s = d.stats();
  EXPECT_EQ(s.connects, 1u);
  EXPECT_EQ(s.connect_failures, 0u);
  EXPECT_GE(s.stream_stops, 1u);
  EXPECT_GE(s.unexpected_replies, 3u);  // the MD ack and the blocks in flight
}

TEST_F(UrgDriverPty, BadSumsAreCountedAndTheScanDropped) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  cfg.faults.bad_scan_sum_every_nth = 2;  // every other block
  start_emulator(cfg);
  auto d = make_driver();
  EXPECT_EQ(read_scans(*d, 5, 2s), 5) << d->last_error();
  const auto s = d->stats();
  const auto e = emulator_->stats();
  EXPECT_GE(s.dropped_bad_sum, 3u);
  EXPECT_GE(s.bad_sum_lines, s.dropped_bad_sum);
  EXPECT_LE(s.dropped_bad_sum, e.model.bad_sums_injected);
  EXPECT_EQ(s.connects, 1u);  // the stream survives
  EXPECT_EQ(s.reconnects, 0u);
}

TEST_F(UrgDriverPty, SurvivesAVvReplyWithAnExtraLine) {
  // The firmware quirk (UrgFaults::vv_extra_line), from the SCIP 1.1 boot as on a real unit.
  UrgEmulatorConfig cfg;
  cfg.faults.vv_extra_line = true;
  start_emulator(cfg);
  auto d = make_driver();
  EXPECT_EQ(read_scans(*d, 5, 3s), 5) << d->last_error();
  const auto s = d->stats();
  EXPECT_EQ(s.connects, 1u);
  EXPECT_EQ(s.connect_failures, 0u);
  EXPECT_EQ(s.reconnects, 0u);
  EXPECT_GE(s.sum_warnings, 1u) << "the extra line is counted";
  ASSERT_TRUE(d->version());
  EXPECT_EQ(d->version()->serial, "H0614967");
  // The replies after VV (II, TM, MD) were read as their own: nothing dropped as unexpected.
  EXPECT_EQ(s.unexpected_replies, 0u);
  EXPECT_EQ(s.garbage_lines, 0u);
}

TEST_F(UrgDriverPty, GarbageLinesAreSkipped) {
  UrgEmulatorConfig cfg;
  cfg.faults.garbage_probability = 0.4;
  cfg.faults.garbage_max_chars = 150;  // some overlong (> 128) lines too
  start_emulator(cfg);
  auto d = make_driver();
  EXPECT_EQ(read_scans(*d, 10, 3s), 10) << d->last_error();
  const auto s = d->stats();
  EXPECT_GT(emulator_->stats().model.garbage_lines_injected, 3u);
  EXPECT_GT(s.garbage_lines + s.overlong, 0u);
  EXPECT_EQ(s.reconnects, 0u);
}

TEST_F(UrgDriverPty, DroppedBytesLoseScansButNeverCorruptOne) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  cfg.model.seed = 7;
  cfg.faults.drop_byte_probability = 3e-4;  // ≈ 0.6 lost bytes per 2137-byte block (A1)
  start_emulator(cfg);
  auto d = make_driver();
  EXPECT_EQ(read_scans(*d, 12, 3s), 12) << d->last_error();
  const auto s = d->stats();
  EXPECT_GT(emulator_->stats().model.bytes_dropped, 0u);
  EXPECT_GT(s.dropped_bad_sum + s.dropped_malformed + s.bad_status_lines + s.garbage_lines +
                s.overlong,
            0u);
}

TEST_F(UrgDriverPty, SilenceLeadsToOneReconnect) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  start_emulator(cfg);
  auto d = make_driver();
  ASSERT_EQ(read_scans(*d, 2, 2s), 2);
  emulator_->set_silent(true);
  const Nanos silent_at = clock_.now();
  LaserScan scan;
  // No scan for silence_timeout (1 s) → disconnect; QT unanswered → backoff.
  EXPECT_FALSE(d->read(scan, 1500ms));
  EXPECT_EQ(d->stats().silences, 1u);
  EXPECT_FALSE(d->connected());
  emulator_->set_silent(false);
  const Nanos talking_at = clock_.now();
  ASSERT_TRUE(d->read(scan, 4s)) << d->last_error();
  expect_scene_ranges(scene_, scan);
  const Nanos back = clock_.now() - talking_at;
  const auto s = d->stats();
  EXPECT_EQ(s.reconnects, 1u);
  EXPECT_EQ(s.connects, 2u);
  EXPECT_LT(back, 3s);  // backoff ≤ 2 s plus a start-up
  EXPECT_LT(clock_.now() - silent_at, 6s);
  std::printf("[ figures ] back %.0f ms after the sensor talked again (%llu failed attempts)\n",
              to_seconds(back) * 1000.0, static_cast<unsigned long long>(s.connect_failures));
}

TEST_F(UrgDriverPty, UnplugAndReplugReconnectWithinTheBackoffBound) {
  start_emulator();
  UrgDriverConfig dc;
  auto d = make_driver(dc);
  ASSERT_EQ(read_scans(*d, 2, 3s), 2) << d->last_error();
  emulator_->unplug();
  const Nanos unplugged_at = clock_.now();
  LaserScan scan;
  EXPECT_FALSE(d->read(scan, 1s));  // EIO, then ENOENT while the node is gone (Part C #10)
  EXPECT_FALSE(std::filesystem::exists(path_));
  const auto during = d->stats();
  EXPECT_EQ(during.reconnects, 1u);
  EXPECT_GE(during.link_errors + during.link_closed, 1u);
  EXPECT_GE(during.open_failures, 1u);
  // Backoff 0.1, 0.2, 0.4, 0.8 s: at most a handful of attempts in a second — no storm.
  EXPECT_LE(during.connect_failures, 5u);
  emulator_->replug();  // a USB-powered sensor reboots: SCIP 1.1 again (A5)
  const Nanos replugged_at = clock_.now();
  ASSERT_TRUE(d->read(scan, 4s)) << d->last_error();
  expect_scene_ranges(scene_, scan);
  const Nanos reconnect_time = clock_.now() - replugged_at;
  const auto s = d->stats();
  EXPECT_EQ(s.connects, 2u);
  EXPECT_EQ(s.scip11_switches, 2u);
  // The wait is bounded by the backoff step reached (≤ backoff_max) plus one start-up.
  EXPECT_LT(reconnect_time, dc.backoff_max + 1s);
  std::printf("[ figures ] unplug→replug %.0f ms, replug→first scan %.0f ms, %llu failed opens"
              "\n",
              to_seconds(replugged_at - unplugged_at) * 1000.0, to_seconds(reconnect_time) * 1000.0,
              static_cast<unsigned long long>(s.open_failures));
}

TEST_F(UrgDriverPty, TimestampsStayMonotonicAcrossThe24BitWrap) {
  UrgEmulatorConfig cfg;
  cfg.model.boot_in_scip2 = true;
  cfg.model.boot_timer_ms = kUrg04lxTimerMask + 1 - 400;  // wraps ≈ 0.4 s after boot (A7)
  start_emulator(cfg);
  auto d = make_driver();
  LaserScan scan;
  Nanos prev{0};
  std::uint32_t prev_ms = 0;
  bool saw_wrap = false;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(d->read(scan, 2s)) << d->last_error();
    if (i > 0) {
      if (scan.sensor_ms < prev_ms) saw_wrap = true;
      EXPECT_NEAR(to_seconds(scan.stamp - prev), 0.1, 0.02) << "scan " << i;
    }
    EXPECT_LT(clock_.now() - scan.stamp, 1s);  // not 2^24 ms off (a wrong unwrap)
    prev = scan.stamp;
    prev_ms = scan.sensor_ms;
  }
  EXPECT_TRUE(saw_wrap);
  const auto s = d->stats();
  EXPECT_EQ(s.timer_wraps, 1u);
  EXPECT_EQ(s.clock_recalibrations, 0u);
  EXPECT_EQ(s.clock_outliers, 0u);
}

TEST_F(UrgDriverPty, CaptureHoldsExactlyTheBytesTheSensorSent) {
  UrgEmulatorConfig cfg;
  cfg.record_output = true;
  start_emulator(cfg);
  UrgDriverConfig dc;
  dc.capture_path = dir_.path() + "/laser.scip";
  {
    auto d = make_driver(dc);
    ASSERT_EQ(read_scans(*d, 3, 3s), 3);
    d->close();  // QT, read through its reply: after that the sensor sends nothing
  }
  // The driver read through the QT reply and closed its capture. Stop the emulator only once it
  // has put exactly as many bytes on the line as the file holds (its stats are updated under its
  // lock after each write), so the comparison below sees everything it sent.
  const auto capture_size = [&] {
    std::error_code ec;
    const auto n = std::filesystem::file_size(dc.capture_path, ec);
    return ec ? std::uintmax_t{0} : n;
  };
  EXPECT_TRUE(wait_until(
      [&] { return capture_size() == emulator_->stats().bytes_written; }, 5s))
      << capture_size() << " bytes captured, " << emulator_->stats().bytes_written << " sent";
  emulator_->stop();
  std::ifstream f(dc.capture_path, std::ios::binary);
  const std::string captured((std::istreambuf_iterator<char>(f)), {});
  const std::string sent = emulator_->sent_bytes();
  EXPECT_GT(captured.size(), 3u * 2000u);
  EXPECT_EQ(captured.size(), sent.size());
  EXPECT_TRUE(captured == sent);
  // The side file: "byte_offset host_time_ns", offsets increasing, times non-decreasing.
  std::ifstream t(dc.capture_path + ".times");
  std::uint64_t off = 0, prev_off = 0;
  long long ns = 0, prev_ns = 0;
  int lines = 0;
  while (t >> off >> ns) {
    if (lines > 0) {
      EXPECT_GT(off, prev_off);
      EXPECT_GE(ns, prev_ns);
    } else {
      EXPECT_EQ(off, 0u);
    }
    prev_off = off;
    prev_ns = ns;
    ++lines;
  }
  EXPECT_GT(lines, 3);
  EXPECT_LT(prev_off, captured.size());
}

TEST(UrgDriverNoDevice, ReadTimesOutWithoutThrowingOrStorming) {
  test_support::TempDir dir;
  SteadyClock clock;
  UrgDriver d(serial::make_serial_link(dir.path() + "/nothing", 19200), clock);
  LaserScan scan;
  const Nanos t0 = clock.now();
  EXPECT_FALSE(d.read(scan, 1s));
  const Nanos took = clock.now() - t0;
  EXPECT_GE(took, 900ms);
  EXPECT_LT(took, 1500ms);
  const auto s = d.stats();
  EXPECT_GE(s.open_failures, 3u);  // 0, 0.1, 0.3, 0.7 s
  EXPECT_LE(s.open_failures, 5u);
  EXPECT_NE(d.last_error().find("No such file"), std::string::npos) << d.last_error();
}

// Under systemd an Ethernet laser whose address the unit does not allow is refused by the
// kernel with EPERM on connect (injected here at the link): the operator log says so plainly and
// names what to run, once per distinct reason.
int refuse_as_the_ip_policy(int, const sockaddr*, socklen_t) {
  errno = EPERM;
  return -1;
}

TEST(UrgDriverNoDevice, AnEthernetLaserBlockedByTheServicesIpPolicyIsLoggedAsSuch) {
  test_support::LogCapture log("laser");
  SteadyClock clock;
  UrgDriver d(serial::make_tcp_link("127.0.0.1", 10940, &refuse_as_the_ip_policy), clock);
  EXPECT_FALSE(d.connect());
  EXPECT_FALSE(d.connect());
  const auto warnings = log.at(spdlog::level::warn);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].text.find("connect failed: "), std::string::npos) << warnings[0].text;
  EXPECT_NE(warnings[0].text.find("connect to 127.0.0.1:10940: blocked by the service's IP policy "
                                  "(IPAddressAllow); run `eyecontact service-network`"),
            std::string::npos)
      << warnings[0].text;
  EXPECT_NE(d.last_error().find("IPAddressAllow"), std::string::npos) << d.last_error();
}

// ----- the clock mapping on its own (pure) ---------------------------------------------------

TEST(SensorClockMapper, UnwrapsThe24BitTimer) {
  SensorClockMapper m;
  const Nanos host0 = 1000s;
  std::uint32_t sensor = kUrg04lxTimerMask - 150;  // 151 ms before the wrap
  Nanos prev{0};
  int wraps = 0;
  for (int i = 0; i < 5; ++i) {
    const auto r = m.map(sensor, host0 + i * 100ms + 30ms, 0ns);
    if (r.wrapped) ++wraps;
    if (i > 0) {
      EXPECT_EQ(r.stamp - prev, 100ms);
    }
    prev = r.stamp;
    sensor = (sensor + 100) & kUrg04lxTimerMask;
  }
  EXPECT_EQ(wraps, 1);
  EXPECT_EQ(m.wraps(), 1u);
}

TEST(SensorClockMapper, TakesTheLeastDelayedSampleAndRejectsJumps) {
  SensorClockMapper m;
  const Nanos offset = 5000s;
  // Latencies 40, 20, 35 ms → the offset settles on the 20 ms sample.
  m.map(0, offset + 40ms, 0ns);
  m.map(100, offset + 100ms + 20ms, 0ns);
  auto r = m.map(200, offset + 200ms + 35ms, 0ns);
  EXPECT_EQ(*m.offset(), offset + 20ms);
  EXPECT_EQ(r.stamp, offset + 200ms + 20ms);
  // One sample 402 s off (Part C #7) is rejected; the stamp uses the old offset.
  r = m.map(300, offset + 300ms + 402s, 0ns);
  EXPECT_TRUE(r.rejected);
  EXPECT_EQ(r.stamp, offset + 300ms + 20ms);
  // Three in a row: the sensor clock really changed; start over.
  r = m.map(400, offset + 400ms + 402s, 0ns);
  EXPECT_TRUE(r.rejected);
  r = m.map(500, offset + 500ms + 402s, 0ns);
  EXPECT_TRUE(r.recalibrated);
  EXPECT_EQ(r.stamp, offset + 500ms + 402s);
}

}  // namespace
}  // namespace eyecontact::scip

namespace eyecontact::scip {
namespace {

// ----- the emulator's scene and scheduled link faults ----------------------------------------

TEST(RoomScene, RangeNoiseFollowsTheDatasheetAccuracyAndIsSeeded) {
  // A wall 0.7 m ahead and a body at 2.35 m: σ = scale × 10 mm below 1 m, scale × 1 % beyond.
  RoomSceneConfig c;
  c.depth_m = 1.0;
  c.laser_to_back_wall_m = 0.3;
  c.width_m = 6.0;
  c.range_noise_scale = 0.5;
  c.noise_seed = 3;
  RoomScene near_wall(c);
  RoomSceneConfig far = c;
  far.depth_m = 6.0;
  far.ellipses.push_back(*parse_ellipse("2.5,0,90,0.25,0.15"));
  RoomScene body(far);
  std::vector<std::uint16_t> ranges(kUrg04lxStepCount);
  double sum_n = 0, sum2_n = 0, sum_f = 0, sum2_f = 0;
  const int n = 2000;
  std::uint16_t first = 0;
  for (int k = 0; k < n; ++k) {
    near_wall.fill(ranges, Nanos{0});
    const double rn = ranges[kUrg04lxFrontStep];
    if (k == 0) first = ranges[kUrg04lxFrontStep];
    sum_n += rn;
    sum2_n += rn * rn;
    body.fill(ranges, Nanos{0});
    const double rf = ranges[kUrg04lxFrontStep];
    sum_f += rf;
    sum2_f += rf * rf;
  }
  const double mean_n = sum_n / n, sd_n = std::sqrt(sum2_n / n - mean_n * mean_n);
  const double mean_f = sum_f / n, sd_f = std::sqrt(sum2_f / n - mean_f * mean_f);
  EXPECT_NEAR(mean_n, 700.0, 0.5);
  EXPECT_NEAR(sd_n, 5.0, 0.4);  // 0.5 × 10 mm (plus the mm quantisation, ≈ 0.3 mm)
  EXPECT_NEAR(mean_f, 2350.0, 1.0);
  EXPECT_NEAR(sd_f, 0.5 * 0.01 * 2350.0, 0.8);
  // The same seed gives the same ranges; exact ranges stay available.
  RoomScene again(c);
  again.fill(ranges, Nanos{0});
  EXPECT_EQ(ranges[kUrg04lxFrontStep], first);
  EXPECT_EQ(near_wall.step_range_mm(kUrg04lxFrontStep), 700);
}

// fill() casts a person's rays only over the steps that person's bounding circle covers: its
// ranges must be exactly the per-step ray casts (step_range_mm), for people near and far, beside,
// behind and around the laser, overlapping each other, in every direction.
TEST(RoomScene, FillCastsExactlyTheRaysOfEveryStep) {
  RoomSceneConfig c;
  c.width_m = 6.0;
  c.depth_m = 7.0;
  c.laser_to_back_wall_m = 3.0;  // room behind the laser too
  RoomScene scene(c);
  std::vector<std::uint16_t> ranges(kUrg04lxStepCount);
  std::uint64_t state = 11;
  auto uniform = [&state](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int hit_steps = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<SceneEllipse> people;
    const int n = 1 + trial % 4;
    for (int i = 0; i < n; ++i) {
      const double d = trial % 10 == 0 && i == 0 ? uniform(0.0, 0.3) : uniform(0.3, 2.8);
      const double phi = uniform(-kPi, kPi);
      people.push_back(SceneEllipse{d * std::cos(phi), d * std::sin(phi), uniform(-kPi, kPi),
                                    uniform(0.05, 0.4), uniform(0.05, 0.3)});
    }
    scene.set_ellipses(people);
    scene.fill(ranges, Nanos{0});
    RoomScene walls(c);  // the room alone, to count the steps a person changes
    for (int step = 0; step < kUrg04lxStepCount; ++step) {
      ASSERT_EQ(ranges[static_cast<std::size_t>(step)], scene.step_range_mm(step))
          << "trial " << trial << " step " << step;
      hit_steps += scene.step_range_mm(step) != walls.step_range_mm(step);
    }
  }
  EXPECT_GT(hit_steps, 300 * 20);  // the people were in view on many steps
}

TEST(RoomScene, SetEllipsesMovesThePeople) {
  RoomSceneConfig c;
  RoomScene scene(c);
  const std::vector<SceneEllipse> one{*parse_ellipse("1.5,0,90,0.25,0.15")};
  scene.set_ellipses(one);
  EXPECT_EQ(scene.step_range_mm(kUrg04lxFrontStep), 1350);
  scene.set_ellipses({});
  EXPECT_EQ(scene.step_range_mm(kUrg04lxFrontStep), 3700);
}

TEST(RoomScene, RayCastsWallsAndEllipses) {
  RoomSceneConfig c;
  c.width_m = 5.0;
  c.depth_m = 4.0;
  c.laser_to_back_wall_m = 0.3;
  RoomScene empty(c);
  EXPECT_EQ(empty.step_range_mm(kUrg04lxFrontStep), 3700);  // the front wall, straight ahead
  EXPECT_EQ(empty.step_range_mm(kUrg04lxFrontStep + 256), 2500);  // +90°: the left wall
  EXPECT_EQ(empty.step_range_mm(kUrg04lxFrontStep - 256), 2500);  // −90°: the right wall
  c.ellipses.push_back(*parse_ellipse("1.5,0,90,0.25,0.15"));  // b axis faces the laser
  RoomScene body(c);
  EXPECT_EQ(body.step_range_mm(kUrg04lxFrontStep), 1350);
  c.ellipses[0].theta_rad = 0.0;  // now the a axis faces it
  EXPECT_EQ(RoomScene(c).step_range_mm(kUrg04lxFrontStep), 1250);
  RoomSceneConfig big;
  big.depth_m = 9.0;
  EXPECT_EQ(RoomScene(big).step_range_mm(kUrg04lxFrontStep), 0) << "beyond DMAX: code 0 (A8)";
}

TEST(RoomScene, ParsesEllipseFlagsAndSceneFiles) {
  std::string err;
  EXPECT_FALSE(parse_ellipse("1,2,3,4", &err));
  EXPECT_NE(err.find("x_m,y_m,theta_deg,a_m,b_m"), std::string::npos);
  EXPECT_FALSE(parse_ellipse("1,2,3,4,5,6"));
  EXPECT_FALSE(parse_ellipse("1,2,3,0,5"));
  EXPECT_FALSE(parse_ellipse("1,x,3,4,5"));
  const auto e = parse_ellipse("1.5,-0.5,45,0.3,0.2");
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->y_m, -0.5);
  EXPECT_NEAR(e->theta_rad, kPi / 4, 1e-12);

  test_support::TempDir dir;
  const std::string file = dir.path() + "/scene.yaml";
  std::ofstream(file) << "room: {width_m: 6.0, depth_m: 5.0, laser_to_back_wall_m: 0.5}\n"
                         "ellipses:\n  - {x_m: 2.0, y_m: 0.5, theta_deg: 30, a_m: 0.3, b_m: 0.2}\n";
  const auto c = load_scene_file(file);
  EXPECT_DOUBLE_EQ(c.width_m, 6.0);
  EXPECT_DOUBLE_EQ(c.depth_m, 5.0);
  ASSERT_EQ(c.ellipses.size(), 1u);
  EXPECT_NEAR(c.ellipses[0].theta_rad, deg_to_rad(30.0), 1e-12);
  std::ofstream(file) << "ellipses:\n  - {x_m: two}\n";
  try {
    load_scene_file(file);
    ADD_FAILURE() << "a bad number must be refused";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("ellipses[0]"), std::string::npos) << ex.what();
  }
}

TEST(UrgEmulatorSchedule, ScheduledUnplugAndReplugAreSurvived) {
  test_support::TempDir dir;
  SteadyClock clock;
  RoomScene scene(test_scene());
  UrgEmulatorConfig cfg;
  cfg.link_path = dir.path() + "/laser";
  cfg.unplug_after_s = 0.5;
  cfg.replug_after_s = 0.4;
  UrgEmulator emu(cfg, scene, clock);
  emu.start();
  UrgDriver d(serial::make_serial_link(cfg.link_path, 19200), clock);
  LaserScan scan;
  int scans_after_replug = 0;
  // Read until the emulator has been through its schedule and the driver streams again (a few
  // scans on the new connection), however long a busy machine takes; the deadline only ends a
  // driver that never comes back.
  const Nanos give_up = clock.now() + 20s;
  while (clock.now() < give_up && scans_after_replug < 3) {
    if (!d.read(scan, 200ms)) continue;
    expect_scene_ranges(scene, scan);
    if (emu.stats().replugs == 1 && d.stats().connects == 2) ++scans_after_replug;
  }
  EXPECT_EQ(scans_after_replug, 3) << "not streaming again within 20 s";
  const auto e = emu.stats();
  EXPECT_EQ(e.unplugs, 1u);
  EXPECT_EQ(e.replugs, 1u);
  EXPECT_EQ(e.boots, 2u);  // the replug power-cycled it
  const auto s = d.stats();
  EXPECT_EQ(s.connects, 2u);
  EXPECT_EQ(s.reconnects, 1u);
  EXPECT_TRUE(d.connected());
}

}  // namespace
}  // namespace eyecontact::scip
