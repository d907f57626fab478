// PtuDriver against PtuEmulator over real pseudo-terminals (no mocked transport): bring-up
// through banner and homing, values read from the unit, move timing, clamping (checked on every
// byte the driver wrote), halt, feedback rate, and the field faults of docs/protocols.md Part C.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/ptu/device_codec.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/ptu/emulator.hpp"
#include "eyecontact/devices/ptu/motion.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "test_support/log_capture.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::ptu {
namespace {

using namespace std::chrono_literals;

constexpr double kD46DegPerPos = kD46ResolutionArcsecPerPos / 3600.0;

// Timing tests: a loaded CI machine may stall a thread for longer than the 250 ms reply timeout
// that suits a real 9600 baud line; a stall must not turn into a resync in the middle of a
// measurement.
PtuDriverOptions patient() {
  PtuDriverOptions o;
  o.reply_timeout = std::chrono::milliseconds(1000);
  return o;
}

std::string stats_text(const PtuDriverStats& st) {
  return "timeouts " + std::to_string(st.timeouts) + ", mismatches " + std::to_string(st.mismatches) +
         ", implausible " + std::to_string(st.implausible_samples) + ", link losses " +
         std::to_string(st.link_losses);
}

struct Rig {
  explicit Rig(PtuEmulatorOptions emu_options = {}, PtuDriverOptions driver_options = {}) {
    path = dir.path() + "/ptu";
    emu_options.link_path = path;
    emu_options.record_input = true;
    emu = std::make_unique<PtuEmulator>(std::move(emu_options), clock);
    driver_options.startup_timeout = 10s;
    driver = std::make_unique<PtuDriver>(serial::make_serial_link(path, 9600), clock,
                                         std::move(driver_options));
  }
  // Polls until pred(state) holds; false on timeout.
  bool poll_until(const std::function<bool(const PtuState&)>& pred, Nanos timeout) {
    const Nanos end = clock.now() + timeout;
    PtuState s;
    while (clock.now() < end) {
      driver->poll(s, 20ms);
      if (pred(s)) return true;
    }
    return false;
  }
  double seconds_since(Nanos t0) const { return to_seconds(clock.now() - t0); }

  test_support::TempDir dir;
  std::string path;
  SteadyClock clock;
  std::unique_ptr<PtuEmulator> emu;
  std::unique_ptr<PtuDriver> driver;
};

PtuCommand move(double pan_deg, double tilt_deg, double speed_deg_s, std::uint32_t seq) {
  PtuCommand c;
  c.kind = PtuCommand::Kind::kMoveTo;
  c.seq = seq;
  c.pan_rad = deg_to_rad(pan_deg);
  c.tilt_rad = deg_to_rad(tilt_deg);
  c.speed_rad_s = deg_to_rad(speed_deg_s);
  return c;
}

struct Sent {
  std::vector<DeviceCommand> commands;
  int count(Op op) const {
    int n = 0;
    for (const auto& c : commands) n += c.op == op ? 1 : 0;
    return n;
  }
  bool has(Op op, std::int32_t value) const {
    for (const auto& c : commands)
      if (c.op == op && c.value == value) return true;
    return false;
  }
};

// Every token the host wrote, parsed with the emulator's own tokenizer.
Sent parse_sent(std::string_view bytes) {
  Sent s;
  CommandTokenizer tok;
  for (const char c : bytes) {
    if (auto cmd = tok.push(c)) s.commands.push_back(*cmd);
  }
  return s;
}

// Nothing outside the unit's limits is ever sent.
void expect_all_within(const Sent& sent, const Params& p) {
  int checked = 0;
  for (const auto& c : sent.commands) {
    EXPECT_EQ(c.status, TokenStatus::kOk);
    if (!c.value) continue;
    const std::int32_t v = *c.value;
    ++checked;
    switch (c.op) {
      case Op::kPanPosition:
        EXPECT_GE(v, p.pan.min_pos);
        EXPECT_LE(v, p.pan.max_pos);
        break;
      case Op::kTiltPosition:
        EXPECT_GE(v, p.tilt.min_pos);
        EXPECT_LE(v, p.tilt.max_pos);
        break;
      case Op::kPanSpeed:
        EXPECT_GE(v, p.pan.lower_speed_pos_s);
        EXPECT_LE(v, p.pan.upper_speed_pos_s);
        break;
      case Op::kTiltSpeed:
        EXPECT_GE(v, p.tilt.lower_speed_pos_s);
        EXPECT_LE(v, p.tilt.upper_speed_pos_s);
        break;
      default:
        ADD_FAILURE() << "unexpected set command " << mnemonic(c.op) << v;
    }
  }
  EXPECT_GT(checked, 0);
}

bool at(const PtuState& s, double pan_deg, double tilt_deg, double tol_deg = 0.06) {
  return !s.moving && std::abs(rad_to_deg(s.pan_rad) - pan_deg) < tol_deg &&
         std::abs(rad_to_deg(s.tilt_rad) - tilt_deg) < tol_deg;
}

// Position only: the first feedback sample at the target (timing tests).
bool at_pos(const PtuState& s, double pan_deg, double tilt_deg, double tol_deg = 0.06) {
  return std::abs(rad_to_deg(s.pan_rad) - pan_deg) < tol_deg &&
         std::abs(rad_to_deg(s.tilt_rad) - tilt_deg) < tol_deg;
}

// The model's own motion profile gives the expected duration of a move.
double expected_move_s(double distance_pos, double speed_pos_s, double base_pos_s,
                       double accel_pos_s2) {
  AxisMotion m;
  m.move_to(distance_pos, MotionLimits{speed_pos_s, base_pos_s, accel_pos_s2}, Nanos{0});
  return to_seconds(m.end_time());
}

// ---- Bring-up --------------------------------------------------------------------------------

TEST(PtuDriver, BringUpSurvivesBannerAndPowerUpHoming) {
  PtuEmulatorOptions e;
  e.params.power_up_banner = true;
  e.params.power_up_homing = 300ms;
  Rig rig(e);
  const Nanos t0 = rig.clock.now();
  ASSERT_TRUE(rig.driver->start());
  const double took = rig.seconds_since(t0);
  EXPECT_GE(took, 0.25);  // it had to wait for the homing (the emulator started just before)
  EXPECT_LT(took, 3.0);
  EXPECT_TRUE(rig.driver->connected());
  EXPECT_NE(rig.driver->unit().firmware.find("Pan-Tilt Controller"), std::string::npos);
  // "### PAN-TILT CONTROLLER", the version line and "Initializing...*" are no replies (C #13).
  EXPECT_GE(rig.driver->stats().garbage_lines, 2u);
  const Sent sent = parse_sent(rig.emu->received());
  EXPECT_GE(sent.count(Op::kTerse), 1);
  EXPECT_GE(sent.count(Op::kEchoDisable), 1);
  EXPECT_GE(sent.count(Op::kControlIndependent), 1);
  EXPECT_GE(sent.count(Op::kImmediate), 1);
  EXPECT_EQ(sent.count(Op::kReset), 0);  // start-up never recalibrates (Part C #15)
}

TEST(PtuDriver, BringUpSurvivesBusyAnswersDuringHoming) {
  PtuEmulatorOptions e;
  e.params.power_up_homing = 400ms;
  e.faults.startup_busy = true;  // "odd answers" while calibrating (B7)
  Rig rig(e);
  ASSERT_TRUE(rig.driver->start());
  EXPECT_GE(rig.driver->stats().failures, 1u);
  EXPECT_GE(rig.driver->stats().connect_attempts, 2u);
  EXPECT_TRUE(rig.driver->connected());
}

TEST(PtuDriver, NoDeviceMeansFalseNotAThrowAndCommandsAreDropped) {
  test_support::TempDir dir;
  SteadyClock clock;
  PtuDriverOptions o;
  o.startup_timeout = 400ms;
  PtuDriver driver(serial::make_serial_link(dir.path() + "/nothing", 9600), clock, o);
  EXPECT_FALSE(driver.start());
  driver.command(move(10, 0, 50, 1));
  EXPECT_EQ(driver.stats().commands_dropped, 1u);
  PtuState s;
  const Nanos t0 = clock.now();
  EXPECT_FALSE(driver.poll(s, 200ms));
  EXPECT_LT(to_seconds(clock.now() - t0), 1.0);
  EXPECT_FALSE(s.connected);
}

TEST(PtuDriver, ResolutionLimitsAndSpeedsComeFromTheUnitAndFollowAPowerCycle) {
  PtuEmulatorOptions e;
  e.params.pan.resolution_arcsec_per_pos = 92.5714;  // a D300-style unit (B5)
  e.params.tilt.resolution_arcsec_per_pos = 46.2857;
  e.params.pan.min_pos = -1500;
  e.params.pan.max_pos = 1600;
  e.params.tilt.min_pos = -400;
  e.params.tilt.max_pos = 300;
  e.params.pan.upper_speed_pos_s = 2500;
  e.params.pan.lower_speed_pos_s = 50;
  e.params.tilt.upper_speed_pos_s = 2000;
  e.params.tilt.lower_speed_pos_s = 40;
  Rig rig(e);
  ASSERT_TRUE(rig.driver->start());
  const PtuUnitInfo& u = rig.driver->unit();
  EXPECT_DOUBLE_EQ(u.pan_resolution_arcsec, 92.5714);
  EXPECT_DOUBLE_EQ(u.tilt_resolution_arcsec, 46.2857);
  EXPECT_EQ(u.pan_min_pos, -1500);
  EXPECT_EQ(u.pan_max_pos, 1600);
  EXPECT_EQ(u.tilt_min_pos, -400);
  EXPECT_EQ(u.tilt_max_pos, 300);
  EXPECT_EQ(u.pan_upper_speed_pos_s, 2500);
  EXPECT_EQ(u.tilt_lower_speed_pos_s, 40);
  EXPECT_NEAR(rad_to_deg(u.pan_max_rad()), 1600 * 92.5714 / 3600.0, 1e-9);

  // Another unit after a power cycle (limits are found at reset, D46-16): the driver notices
  // (silence while homing, then factory echo/verbose replies) and reads everything again.
  Params p2;
  p2.pan.min_pos = -2000;
  p2.pan.max_pos = 2100;
  p2.tilt.min_pos = -700;
  p2.tilt.max_pos = 500;
  p2.power_up_homing = 300ms;
  rig.emu->power_cycle(p2);
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) {
    return s.connected && rig.driver->stats().reconnects >= 1;
  }, 8s));
  EXPECT_EQ(rig.driver->unit().pan_min_pos, -2000);
  EXPECT_EQ(rig.driver->unit().pan_max_pos, 2100);
  EXPECT_EQ(rig.driver->unit().tilt_max_pos, 500);
  EXPECT_DOUBLE_EQ(rig.driver->unit().pan_resolution_arcsec, kD46ResolutionArcsecPerPos);
  rig.driver->command(move(180, 90, 50, 7));  // beyond both new limits
  EXPECT_TRUE(rig.poll_until([&](const PtuState& s) {
    return !s.moving && rig.emu->position_pos(Axis::kPan) == 2100.0 &&
           rig.emu->position_pos(Axis::kTilt) == 500.0;
  }, 10s));
}

// ---- Moves -----------------------------------------------------------------------------------

TEST(PtuDriver, HeadTurnAt120DegPerSecondTakesTheProfiledTime) {
  Rig rig({}, patient());
  ASSERT_TRUE(rig.driver->start());
  const double target_deg = 60.0;
  const Nanos t0 = rig.clock.now();
  rig.driver->command(move(target_deg, 0, 120, 1));
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at_pos(s, target_deg, 0); }, 5s));
  const double took = rig.seconds_since(t0);
  const double speed_pos_s = std::round(120.0 / kD46DegPerPos);  // 2333 pos/s
  const double dist_pos = std::round(target_deg / kD46DegPerPos);
  const double expected = expected_move_s(dist_pos, speed_pos_s, kD46BaseSpeedPosS, kD46AccelPosS2);
  std::printf("[ measure  ] 60 deg at 120 deg/s: %.3f s (profile %.3f s, no-accel %.3f s)\n", took,
              expected, target_deg / 120.0);
  // Never early; late by one feedback period (20 Hz) plus pty latency and scheduling on a
  // loaded machine.
  EXPECT_GE(took, expected - 0.02);
  EXPECT_LE(took, expected + 0.15) << stats_text(rig.driver->stats());
  const Sent sent = parse_sent(rig.emu->received());
  EXPECT_TRUE(sent.has(Op::kPanSpeed, static_cast<std::int32_t>(speed_pos_s)));
  EXPECT_TRUE(sent.has(Op::kPanPosition, static_cast<std::int32_t>(dist_pos)));
  EXPECT_EQ(rig.driver->state().last_seq, 1u);
}

TEST(PtuDriver, HeadTurnWithFastAccelerationIsDistanceOverSpeed) {
  PtuEmulatorOptions e;
  e.params.pan.accel_pos_s2 = 200000;
  Rig rig(e, patient());
  ASSERT_TRUE(rig.driver->start());
  const Nanos t0 = rig.clock.now();
  rig.driver->command(move(-60, 0, 120, 1));
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at_pos(s, -60, 0); }, 5s));
  const double took = rig.seconds_since(t0);
  std::printf("[ measure  ] -60 deg at 120 deg/s, fast accel: %.3f s (nominal 0.500 s)\n", took);
  EXPECT_GE(took, 0.5 - 0.02);
  EXPECT_LE(took, 0.5 + 0.15) << stats_text(rig.driver->stats());
}

TEST(PtuDriver, HeadShakeAt240DegPerSecondIsClampedToTheUnitsUpperSpeed) {
  Rig rig({}, patient());
  ASSERT_TRUE(rig.driver->start());
  const Nanos t0 = rig.clock.now();
  rig.driver->command(move(30, 0, 240, 1));
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at_pos(s, 30, 0); }, 5s));
  const double took = rig.seconds_since(t0);
  const double dist_pos = std::round(30.0 / kD46DegPerPos);
  const double expected = expected_move_s(dist_pos, kD46UpperSpeedPosS, kD46BaseSpeedPosS, kD46AccelPosS2);
  std::printf("[ measure  ] 30 deg at 240->149 deg/s: %.3f s (profile %.3f s)\n", took, expected);
  EXPECT_GE(took, expected - 0.02);
  EXPECT_LE(took, expected + 0.15) << stats_text(rig.driver->stats());
  const Sent sent = parse_sent(rig.emu->received());
  EXPECT_TRUE(sent.has(Op::kPanSpeed, kD46UpperSpeedPosS));
  EXPECT_TRUE(sent.has(Op::kTiltSpeed, kD46UpperSpeedPosS));
  EXPECT_EQ(rig.driver->stats().speed_clamps, 2u);  // pan and tilt
  EXPECT_EQ(rig.emu->model_stats().errors_sent, 0u);
  // The same speed again: no new PS/TS on the wire (already set) and counted again.
  rig.driver->command(move(-30, 0, 240, 2));
  EXPECT_EQ(parse_sent(rig.emu->received()).count(Op::kPanSpeed), 1);
  EXPECT_EQ(rig.driver->stats().speed_clamps, 4u);
  expect_all_within(parse_sent(rig.emu->received()), Params{});
}

TEST(PtuDriver, TargetsBeyondTheLimitsAreClampedAndNeverSent) {
  test_support::TempDir cap_dir;
  PtuDriverOptions o;
  o.capture_path = cap_dir.path() + "/ptu.log";
  Rig rig({}, o);
  ASSERT_TRUE(rig.driver->start());
  const Params p;
  rig.driver->command(move(200, 80, 149, 1));  // beyond PX and TX
  ASSERT_TRUE(rig.poll_until([&](const PtuState&) {
    return rig.emu->position_pos(Axis::kPan) == p.pan.max_pos &&
           rig.emu->position_pos(Axis::kTilt) == p.tilt.max_pos;
  }, 6s));
  rig.driver->command(move(-1000, -90, 149, 2));  // beyond PN and TN
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) {
    return !s.moving && rig.emu->position_pos(Axis::kPan) == p.pan.min_pos &&
           rig.emu->position_pos(Axis::kTilt) == p.tilt.min_pos;
  }, 8s));
  EXPECT_EQ(rig.driver->stats().position_clamps, 4u);
  EXPECT_EQ(rig.emu->model_stats().errors_sent, 0u);  // the unit never had to refuse
  EXPECT_NEAR(rad_to_deg(rig.driver->state().pan_rad), p.pan.min_pos * kD46DegPerPos, 1e-9);
  const Sent sent = parse_sent(rig.emu->received());
  expect_all_within(sent, p);
  EXPECT_TRUE(sent.has(Op::kPanPosition, p.pan.max_pos));
  EXPECT_TRUE(sent.has(Op::kTiltPosition, p.tilt.min_pos));

  // The ptu.log capture holds the same dialogue, both directions.
  std::ifstream in(o.capture_path);
  std::string line, tx;
  int rx_lines = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double t = 0;
    std::string dir;
    ls >> t >> dir;
    ASSERT_GT(t, 0.0) << line;
    if (dir == ">") tx += line.substr(line.find('>') + 2);
    if (dir == "<") ++rx_lines;
  }
  EXPECT_GT(rx_lines, 10);
  const Sent captured = parse_sent(tx);
  expect_all_within(captured, p);
  EXPECT_TRUE(captured.has(Op::kPanPosition, p.pan.max_pos));
}

TEST(PtuDriver, HaltStopsShortOfTheTarget) {
  Rig rig;
  ASSERT_TRUE(rig.driver->start());
  rig.driver->command(move(100, 0, 20, 1));
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return rad_to_deg(s.pan_rad) > 5.0; }, 3s));
  PtuCommand h;
  h.kind = PtuCommand::Kind::kHalt;
  h.seq = 2;
  rig.driver->command(h);
  EXPECT_EQ(rig.driver->state().last_seq, 2u);
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return !s.moving; }, 3s));
  const double stopped_deg = rad_to_deg(rig.driver->state().pan_rad);
  EXPECT_LT(stopped_deg, 30.0);
  EXPECT_GT(stopped_deg, 5.0);
  rig.poll_until([](const PtuState&) { return false; }, 400ms);
  EXPECT_NEAR(rad_to_deg(rig.driver->state().pan_rad), stopped_deg, 1e-9);  // it stays
  EXPECT_FALSE(rig.emu->moving(Axis::kPan));
  EXPECT_EQ(parse_sent(rig.emu->received()).count(Op::kHalt), 1);
}

TEST(PtuDriver, FeedbackIsAtLeast10HzWhileMovingAndSlowWhenIdle) {
  Rig rig;
  ASSERT_TRUE(rig.driver->start());
  // Idle: a few liveness polls per second, not a flood (flir_ptu #27).
  const std::uint64_t idle0 = rig.driver->stats().feedback_samples;
  rig.poll_until([](const PtuState&) { return false; }, 1s);
  const std::uint64_t idle_samples = rig.driver->stats().feedback_samples - idle0;
  EXPECT_LE(idle_samples, 3u);
  EXPECT_GE(idle_samples, 1u);

  rig.driver->command(move(90, 0, 60, 1));
  std::vector<Nanos> stamps;
  PtuState s;
  const Nanos end = rig.clock.now() + 5s;
  while (rig.clock.now() < end) {
    if (rig.driver->poll(s, 20ms) && s.moving) stamps.push_back(s.stamp);
    if (at(s, 90, 0)) break;
  }
  ASSERT_GE(stamps.size(), 10u);
  const double span_s = to_seconds(stamps.back() - stamps.front());
  const double rate_hz = static_cast<double>(stamps.size() - 1) / span_s;
  double worst_gap_s = 0;
  for (std::size_t i = 1; i < stamps.size(); ++i)
    worst_gap_s = std::max(worst_gap_s, to_seconds(stamps[i] - stamps[i - 1]));
  std::printf("[ measure  ] feedback while moving: %.1f Hz over %.2f s, worst gap %.3f s; idle %llu/s\n",
              rate_hz, span_s, worst_gap_s, static_cast<unsigned long long>(idle_samples));
  EXPECT_GE(rate_hz, 10.0);
  EXPECT_LT(worst_gap_s, 0.1);
}

TEST(PtuDriver, HomeIsAMoveToZeroAndRecalibrateSendsR) {
  PtuEmulatorOptions e;
  e.params.reset_duration = 300ms;
  Rig rig(e);
  ASSERT_TRUE(rig.driver->start());
  rig.driver->command(move(20, -10, 100, 1));
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at(s, 20, -10); }, 3s));
  PtuCommand home;
  home.kind = PtuCommand::Kind::kHome;
  home.seq = 2;
  home.speed_rad_s = deg_to_rad(100);
  rig.driver->command(home);
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at(s, 0, 0); }, 3s));
  EXPECT_EQ(parse_sent(rig.emu->received()).count(Op::kReset), 0);  // Part C #15

  const Nanos t0 = rig.clock.now();
  EXPECT_TRUE(rig.driver->recalibrate());
  EXPECT_GE(rig.seconds_since(t0), 0.28);
  EXPECT_EQ(parse_sent(rig.emu->received()).count(Op::kReset), 1);
  EXPECT_TRUE(rig.driver->connected());
  EXPECT_EQ(rig.driver->unit().pan_max_pos, kD46PanMaxPos);
}

// ---- Faults ----------------------------------------------------------------------------------

TEST(PtuDriver, GarbageLinesAreCountedAndIgnored) {
  PtuEmulatorOptions e;
  e.faults.garbage_line_probability = 0.3;
  e.faults.unsolicited_after = 500ms;  // flir_ptu #22
  e.faults.seed = 7;
  Rig rig(e);
  ASSERT_TRUE(rig.driver->start());
  for (int i = 0; i < 4; ++i) {
    const double pan = i % 2 == 0 ? 15.0 : -15.0;
    rig.driver->command(move(pan, 5, 120, static_cast<std::uint32_t>(i + 1)));
    ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at(s, pan, 5); }, 3s)) << i;
  }
  const PtuDriverStats& st = rig.driver->stats();
  std::printf("[ measure  ] garbage: %llu lines, %llu mismatches, %llu resyncs\n",
              static_cast<unsigned long long>(st.garbage_lines),
              static_cast<unsigned long long>(st.mismatches),
              static_cast<unsigned long long>(st.resyncs));
  EXPECT_GE(st.garbage_lines, 5u);
  EXPECT_EQ(st.link_losses, 0u);
  EXPECT_EQ(st.commands_sent, 4u);
  EXPECT_EQ(rig.driver->state().last_seq, 4u);
}

TEST(PtuDriver, DroppedBytesAreSurvivedAndNeverLeadOutsideTheLimits) {
  Rig rig;
  ASSERT_TRUE(rig.driver->start());
  rig.emu->with_faults([](Faults& f) {
    f.drop_byte_probability = 0.02;
    f.seed = 11;
  });
  for (int i = 0; i < 8; ++i) {
    const double pan = i % 2 == 0 ? 10.0 : -10.0;
    rig.driver->command(move(pan, 0, 149, static_cast<std::uint32_t>(i + 1)));
    rig.poll_until([&](const PtuState& s) { return at(s, pan, 0); }, 2s);
  }
  rig.emu->with_faults([](Faults& f) { f.drop_byte_probability = 0.0; });
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return s.connected; }, 6s));
  rig.driver->command(move(25, 3, 149, 100));
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) { return at(s, 25, 3); }, 6s));
  const PtuDriverStats& st = rig.driver->stats();
  const std::uint64_t trouble = st.timeouts + st.mismatches + st.implausible_samples + st.garbage_lines;
  std::printf("[ measure  ] dropped %llu bytes: %llu timeouts, %llu mismatches, %llu implausible, "
              "%llu garbage, %llu resyncs, %llu link losses\n",
              static_cast<unsigned long long>(rig.emu->model_stats().bytes_dropped),
              static_cast<unsigned long long>(st.timeouts), static_cast<unsigned long long>(st.mismatches),
              static_cast<unsigned long long>(st.implausible_samples),
              static_cast<unsigned long long>(st.garbage_lines), static_cast<unsigned long long>(st.resyncs),
              static_cast<unsigned long long>(st.link_losses));
  EXPECT_GT(rig.emu->model_stats().bytes_dropped, 0u);
  EXPECT_GT(trouble, 0u);
  EXPECT_GT(st.resyncs, 0u);
  expect_all_within(parse_sent(rig.emu->received()), Params{});
}

TEST(PtuDriver, SilenceIsDetectedAndTheDriverReconnectsWhenTheUnitTalksAgain) {
  Rig rig;
  ASSERT_TRUE(rig.driver->start());
  const Nanos t_silent = rig.clock.now();
  rig.emu->set_silent(true);
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return !s.connected; }, 5s));
  const double detect_s = rig.seconds_since(t_silent);
  rig.poll_until([](const PtuState&) { return false; }, 1500ms);  // stays down, no storm
  const std::uint64_t attempts_while_silent = rig.driver->stats().connect_attempts;
  rig.emu->set_silent(false);
  const Nanos t_back = rig.clock.now();
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return s.connected; }, 5s));
  const double back_s = rig.seconds_since(t_back);
  std::printf("[ measure  ] silence detected after %.2f s, reconnected %.2f s after it ended "
              "(%llu bring-up attempts)\n",
              detect_s, back_s, static_cast<unsigned long long>(attempts_while_silent));
  const PtuDriverStats& st = rig.driver->stats();
  EXPECT_GE(st.timeouts, 3u);
  EXPECT_EQ(st.link_losses, 1u);
  EXPECT_EQ(st.reconnects, 1u);
  EXPECT_LT(detect_s, 2.5);
  EXPECT_LT(back_s, 3.0);
  EXPECT_LE(attempts_while_silent, 12u);
}

TEST(PtuDriver, UnplugAndReplugReconnectWithBackoff) {
  Rig rig;
  ASSERT_TRUE(rig.driver->start());
  rig.driver->command(move(10, 0, 100, 1));
  const Nanos t_unplug = rig.clock.now();
  rig.emu->unplug();
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return !s.connected; }, 3s));
  const double detect_s = rig.seconds_since(t_unplug);
  const std::uint64_t attempts0 = rig.driver->stats().connect_attempts;
  rig.poll_until([](const PtuState&) { return false; }, 1s);  // ENOENT while unplugged
  const std::uint64_t attempts_unplugged = rig.driver->stats().connect_attempts - attempts0;
  const Nanos t_replug = rig.clock.now();
  rig.emu->replug();
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return s.connected; }, 5s));
  const double back_s = rig.seconds_since(t_replug);
  const PtuDriverStats& st = rig.driver->stats();
  std::printf("[ measure  ] unplug detected after %.3f s; %llu attempts in 1 s unplugged; "
              "reconnected %.2f s after replug (%.2f s after the loss)\n",
              detect_s, static_cast<unsigned long long>(attempts_unplugged), back_s,
              to_seconds(st.last_reconnect_duration));
  EXPECT_LT(detect_s, 1.0);
  EXPECT_LE(attempts_unplugged, 6u);  // backoff, not a storm
  EXPECT_GE(attempts_unplugged, 2u);
  EXPECT_LT(back_s, 2.5);
  EXPECT_EQ(st.link_losses, 1u);
  EXPECT_EQ(st.reconnects, 1u);
  EXPECT_GT(to_seconds(st.last_reconnect_duration), 0.9);
  // Still usable afterwards.
  rig.driver->command(move(-10, 0, 100, 2));
  EXPECT_TRUE(rig.poll_until([&](const PtuState& s) { return at(s, -10, 0); }, 3s));
}

TEST(PtuDriver, ScheduledUnplugAndSilenceOfTheEmulatorAreSurvived) {
  PtuEmulatorOptions e;
  e.unplug_after = 400ms;
  e.replug_after = 600ms;
  e.silence_after = 2500ms;
  e.silence_for = 1s;
  Rig rig(e);
  ASSERT_TRUE(rig.driver->start());
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) {
    return s.connected && rig.driver->stats().reconnects >= 1;
  }, 5s));
  EXPECT_EQ(rig.emu->unplugs(), 1u);
  ASSERT_TRUE(rig.poll_until([&](const PtuState& s) {
    return s.connected && rig.driver->stats().reconnects >= 2;
  }, 8s));
  EXPECT_EQ(rig.driver->stats().link_losses, 2u);
  rig.driver->command(move(5, 5, 100, 9));
  EXPECT_TRUE(rig.poll_until([&](const PtuState& s) { return at(s, 5, 5); }, 3s));
}

// ---- Motion settings, reach, motion meter (the paper's HT and HS as commanded and measured) ---

int sets_of(const Sent& sent, Op op) {
  int n = 0;
  for (const auto& c : sent.commands) n += c.op == op && c.value ? 1 : 0;
  return n;
}

bool logged(const test_support::LogCapture& log, std::string_view text) {
  for (const auto& m : log.messages())
    if (m.text.find(text) != std::string::npos) return true;
  return false;
}

TEST(PtuDriver, MotionSettingsAreSetAtBringUpCheckedAndReadBack) {
  test_support::LogCapture log("ptu");
  PtuDriverOptions o = patient();
  o.accel_rad_s2 = deg_to_rad(1000.0);     // 19444 pos/s² at 185.1428″
  o.base_speed_rad_s = deg_to_rad(200.0);  // 3889 pos/s: above PU (2902), the unit refuses it
  const auto accel = static_cast<std::int32_t>(std::lround(1000.0 / kD46DegPerPos));
  EXPECT_EQ(accel, 19444);
  Rig rig({}, o);
  ASSERT_TRUE(rig.driver->start());
  const Sent sent = parse_sent(rig.emu->received());
  EXPECT_TRUE(sent.has(Op::kPanAccel, accel));
  EXPECT_TRUE(sent.has(Op::kTiltAccel, accel));
  EXPECT_TRUE(sent.has(Op::kPanBaseSpeed, 3889));
  // What the unit has now, read back: the new ramp, the old base speed.
  EXPECT_EQ(rig.driver->unit().pan_accel_pos_s2, accel);
  EXPECT_EQ(rig.driver->unit().tilt_accel_pos_s2, accel);
  EXPECT_EQ(rig.driver->unit().pan_base_speed_pos_s, kD46BaseSpeedPosS);
  EXPECT_TRUE(logged(log, "PTU refused PB3889")) << "no refusal logged";
  EXPECT_EQ(rig.emu->model_stats().errors_sent, 2u);  // PB and TB

  // The next bring-up finds the ramp already set: PA is not sent again (the unit recomputes its
  // tables on every PA), PB is tried again.
  rig.driver.reset();
  rig.driver = std::make_unique<PtuDriver>(serial::make_serial_link(rig.path, 9600), rig.clock, o);
  ASSERT_TRUE(rig.driver->start());
  const Sent again = parse_sent(rig.emu->received());
  EXPECT_EQ(sets_of(again, Op::kPanAccel), 1);
  EXPECT_EQ(sets_of(again, Op::kPanBaseSpeed), 2);
}

TEST(PtuDriver, AUnitTooSlowForTheConfiguredMotionsIsReportedWithWhatItReaches) {
  test_support::LogCapture log("ptu");
  PtuEmulatorOptions e;
  for (AxisParams* a : {&e.params.pan, &e.params.tilt}) a->upper_speed_pos_s = a->speed_ceiling_pos_s = 1000;
  PtuDriverOptions o = patient();
  o.motion_checks = {{"HT", deg_to_rad(120.0), 0.0},
                     {"HS", deg_to_rad(240.0), deg_to_rad(60.0)},
                     {"AWAY", deg_to_rad(40.0), 0.0}};
  Rig rig(e, o);
  ASSERT_TRUE(rig.driver->start());
  const auto& reach = rig.driver->reach();
  ASSERT_EQ(reach.size(), 3u);
  EXPECT_FALSE(reach[0].reachable);
  EXPECT_FALSE(reach[1].reachable);
  EXPECT_TRUE(reach[2].reachable);
  const double bound_deg_s = 1000.0 * kD46DegPerPos;  // 51.4°/s
  EXPECT_NEAR(rad_to_deg(reach[0].peak_rad_s), bound_deg_s, 0.01);
  EXPECT_LE(rad_to_deg(reach[1].peak_rad_s), bound_deg_s + 0.01);
  EXPECT_NEAR(rad_to_deg(reach[2].peak_rad_s), 40.0, 0.05);
  EXPECT_TRUE(logged(log, "PTU cannot move as configured: HT 120.0°/s: reaches 51.4°/s"));
  EXPECT_TRUE(logged(log, "PTU cannot move as configured: HS 240.0°/s over 60.0°"));
  EXPECT_FALSE(logged(log, "configured: AWAY"));
  // The warnings come once, not at every bring-up with the same figures.
  const auto count = [&] {
    int n = 0;
    for (const auto& m : log.messages()) n += m.text.find("cannot move") != std::string::npos;
    return n;
  };
  EXPECT_EQ(count(), 2);
}

TEST(PtuDriver, MotionMeterMeasuresThePeakSpeedAndSwingOfAShake) {
  // The simulated lab's unit: a PTU-D46-17 in full step at 2000°/s².
  PtuEmulatorOptions e;
  e.params.pan = d46_17_axis(Axis::kPan, StepMode::kFull);
  e.params.tilt = d46_17_axis(Axis::kTilt, StepMode::kFull);
  PtuDriverOptions o = patient();
  o.accel_rad_s2 = deg_to_rad(2000.0);
  Rig rig(e, o);
  ASSERT_TRUE(rig.driver->start());
  PtuCommand first = move(30, 0, 240, 1);
  first.start_meter = true;
  rig.driver->command(first);
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return at(s, 30, 0, 0.11); }, 3s));
  rig.driver->command(move(-30, 0, 240, 2));
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return at(s, -30, 0, 0.11); }, 3s));
  rig.driver->command(move(0, 0, 240, 3));
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return at(s, 0, 0, 0.11); }, 3s));
  const PtuMeter m = rig.driver->state().meter;
  std::printf("[ measure  ] shake ±30° at 240°/s: peak %.1f°/s, swing %.2f°, %u samples\n",
              rad_to_deg(m.peak_speed_rad_s), rad_to_deg(m.swing_rad()), m.samples);
  EXPECT_EQ(m.seq, 1u);
  EXPECT_NEAR(rad_to_deg(m.swing_rad()), 60.0, 0.2);
  EXPECT_GE(rad_to_deg(m.peak_speed_rad_s), 220.0);
  EXPECT_LE(rad_to_deg(m.peak_speed_rad_s), 240.0 * 1.1);
  EXPECT_GT(m.samples, 15u);  // polled fast while moving
  // A new meter starts with its command: a 10° turn at 60°/s.
  PtuCommand turn = move(10, 0, 60, 4);
  turn.start_meter = true;
  rig.driver->command(turn);
  ASSERT_TRUE(rig.poll_until([](const PtuState& s) { return at(s, 10, 0, 0.11); }, 3s));
  const PtuMeter t = rig.driver->state().meter;
  std::printf("[ measure  ] turn 10° at 60°/s: peak %.1f°/s, swing %.2f°, %u samples\n",
              rad_to_deg(t.peak_speed_rad_s), rad_to_deg(t.swing_rad()), t.samples);
  EXPECT_EQ(t.seq, 4u);
  EXPECT_NEAR(rad_to_deg(t.swing_rad()), 10.0, 0.2);
  EXPECT_NEAR(rad_to_deg(t.peak_speed_rad_s), 60.0, 6.0);
}

}  // namespace
}  // namespace eyecontact::ptu
