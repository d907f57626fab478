// UrgModel: the URG-04LX device model against the host-side parser (docs/protocols.md A3, A5, A7,
// A9, A10), including every fault knob.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"

namespace eyecontact::scip {
namespace {

using std::chrono::milliseconds;

// A host wired to a model: what the model says goes straight into a ReplyParser.
class Host {
 public:
  explicit Host(UrgModelConfig cfg = scip2_config(), RangeSource* scene = nullptr)
      : model(std::move(cfg), scene ? *scene : constant_) {}

  static UrgModelConfig scip2_config() {
    UrgModelConfig c;
    c.boot_in_scip2 = true;
    return c;
  }

  // Sends bytes at `now`; returns what the sensor answered (raw bytes).
  std::string send(std::string_view bytes, Nanos now) {
    model.receive(bytes, now);
    return pump();
  }
  std::string at(Nanos now) {
    model.advance(now);
    return pump();
  }
  std::string pump() {
    const std::string out = model.take_output();
    parser.feed_all(std::span<const char>(out), [&](const Reply& r) {
      statuses.emplace_back(r.status().text());
      echoes.emplace_back(r.echo());
      if (r.command() == Command::kVV) vv = decode_vv(r);
      if (r.command() == Command::kII) ii = decode_ii(r);
      if (r.command() == Command::kTM) tm1 = decode_tm1(r);
      if (!is_scan_command(r.command())) return;
      LaserScan s;
      ScanInfo info;
      const DecodeError e = decode_scan(r, s, &info);
      if (e == DecodeError::kNotAScan) return;
      scan_errors.push_back(e);
      if (e == DecodeError::kNone) {
        scans.push_back(s);
        remaining.push_back(info.echo.params.count);
      }
    });
    return out;
  }
  std::size_t failed_scans() const {
    std::size_t n = 0;
    for (auto e : scan_errors) n += e != DecodeError::kNone;
    return n;
  }

  ConstantRange constant_{1500};
  UrgModel model;
  ReplyParser parser;
  std::vector<std::string> statuses;
  std::vector<std::string> echoes;
  std::vector<LaserScan> scans;
  std::vector<int> remaining;
  std::vector<DecodeError> scan_errors;
  std::optional<VersionInfo> vv;
  std::optional<SensorState> ii;
  std::optional<std::uint32_t> tm1;
};

Nanos ms(std::int64_t v) { return milliseconds(v); }

TEST(UrgModel, BootsInScip11AndSwitches) {
  Host h(UrgModelConfig{});
  EXPECT_FALSE(h.model.scip2());
  EXPECT_EQ(h.send("QT\n", ms(0)), "QT\nE\n\n");  // urg_c's mode probe (A3)
  EXPECT_EQ(h.send("SCIP2.0\n", ms(1)), "SCIP2.0\n0\n\n");  // A2
  EXPECT_TRUE(h.model.scip2());
  EXPECT_EQ(h.send("QT\n", ms(2)), "QT\n00P\n\n");
  EXPECT_EQ(h.send("SCIP2.0\n", ms(3)), "SCIP2.0\n0Ee\n\n");  // not a command in 2.0 mode
  EXPECT_EQ(h.parser.stats().errors(), 0u);
}

TEST(UrgModel, A9SessionByteExact) {
  UrgModelConfig cfg = Host::scip2_config();
  cfg.boot_timer_ms = 56;  // so the revolution starting at 123.400 s reads 123456 ms
  FunctionRange scene([](int step, Nanos) -> std::uint16_t {
    switch (step) {
      case 384: return 1000;
      case 385: return 1234;
      case 386: return 5432;
      default: return 3000;
    }
  });
  Host h(cfg, &scene);
  EXPECT_EQ(h.send("MD0384038601001\n", ms(123'350)), "MD0384038601001\n00P\n\n");
  EXPECT_TRUE(h.model.laser_on());
  EXPECT_EQ(h.at(ms(123'499)), "");  // the revolution is not complete yet
  EXPECT_EQ(h.at(ms(123'500)), "MD0384038601000\n99b\n0N90W\n0?X0CB1DhI\n\n");
  EXPECT_FALSE(h.model.streaming());
  EXPECT_FALSE(h.model.laser_on());  // off after the last scan (A5)
  EXPECT_EQ(h.at(ms(125'000)), "");
}

TEST(UrgModel, StreamsWithIntervalAndCountsDown) {
  Host h;
  h.send("MD0044072501203\n", ms(50));  // interval 2 → every 300 ms; 3 scans
  h.at(ms(2'000));
  ASSERT_EQ(h.scans.size(), 3u);
  EXPECT_EQ(h.remaining, (std::vector<int>{2, 1, 0}));  // A7
  EXPECT_EQ(h.scans[0].sensor_ms, 100u);
  EXPECT_EQ(h.scans[1].sensor_ms, 400u);
  EXPECT_EQ(h.scans[2].sensor_ms, 700u);
  EXPECT_EQ(h.scans[0].count, 682);
  EXPECT_EQ(h.scans[0].first_step, 44);
  EXPECT_EQ(h.scans[0].ranges_mm[100], 1500);
  EXPECT_FALSE(h.model.laser_on());
}

TEST(UrgModel, UnlimitedStreamUntilQt) {
  Host h;
  h.send("MS0000076803000\n", ms(0));
  h.at(ms(1'000));
  EXPECT_EQ(h.scans.size(), 10u);
  for (int r : h.remaining) EXPECT_EQ(r, 0);
  EXPECT_EQ(h.scans.back().count, 769);  // cluster 3, expanded to one value per step
  // QT arrives after the blocks already due (A9) and stops the stream.
  const std::string out = h.send("QT\n", ms(1'150));
  EXPECT_EQ(out.substr(out.size() - 8), "QT\n00P\n\n");
  EXPECT_EQ(h.scans.size(), 11u);
  h.at(ms(3'000));
  EXPECT_EQ(h.scans.size(), 11u);
  EXPECT_FALSE(h.model.laser_on());
  EXPECT_EQ(h.parser.stats().errors(), 0u);
}

TEST(UrgModel, ClusterGivesMinimumOfGroup) {
  FunctionRange scene([](int step, Nanos) { return static_cast<std::uint16_t>(1000 + step); });
  Host h(Host::scip2_config(), &scene);
  h.send("MD0100010905001\n", ms(0));
  h.at(ms(200));
  ASSERT_EQ(h.scans.size(), 1u);
  EXPECT_EQ(h.scans[0].count, 10);
  EXPECT_EQ(h.scans[0].ranges_mm[0], 1100);
  EXPECT_EQ(h.scans[0].ranges_mm[4], 1100);
  EXPECT_EQ(h.scans[0].ranges_mm[5], 1105);
  EXPECT_EQ(h.scans[0].ranges_mm[9], 1105);
}

TEST(UrgModel, TimerWrapsAt24Bits) {
  UrgModelConfig cfg = Host::scip2_config();
  cfg.boot_timer_ms = kUrg04lxTimerMask - 149;  // 150 ms before the wrap
  Host h(cfg);
  h.send("MD0044072501003\n", ms(0));
  h.at(ms(400));
  ASSERT_EQ(h.scans.size(), 3u);
  // MD at 0 catches the revolution starting at 0.
  EXPECT_EQ(h.scans[0].sensor_ms, kUrg04lxTimerMask - 149);
  EXPECT_EQ(h.scans[1].sensor_ms, kUrg04lxTimerMask - 49);
  EXPECT_EQ(h.scans[2].sensor_ms, 50u);  // wrapped
  EXPECT_EQ(h.model.timer_ms(ms(150)), 0u);
}

TEST(UrgModel, RsResetsTimerAndTm1ReportsIt) {
  Host h;
  h.send("BM\nSS115200\n", ms(10'000));
  EXPECT_TRUE(h.model.laser_on());
  EXPECT_EQ(h.model.bit_rate(), 115200u);
  EXPECT_EQ(h.send("RS\n", ms(20'000)), "RS\n00P\n\n");
  EXPECT_FALSE(h.model.laser_on());
  EXPECT_EQ(h.model.bit_rate(), kUrg04lxDefaultBitRate);
  EXPECT_EQ(h.send("TM0\n", ms(24'000)), "TM0\n00P\n\n");
  EXPECT_EQ(h.send("TM1\n", ms(25'000)), "TM1\n00P\n01>8G\n\n");  // 5000 ms (A5)
  EXPECT_EQ(h.tm1, 5000u);
}

TEST(UrgModel, TimeAdjustModeRefusesOtherCommands) {
  Host h;
  h.send("MD0044072501000\n", ms(0));
  EXPECT_EQ(h.send("TM0\n", ms(10)).substr(0, 10), "TM0\n00P\n\n");
  EXPECT_TRUE(h.model.time_adjust_mode());
  EXPECT_FALSE(h.model.streaming());  // the laser is off in adjust mode
  EXPECT_EQ(h.send("QT\n", ms(20)), "QT\n0Ee\n\n");  // urg_c expects 0E (A3)
  EXPECT_EQ(h.send("BM\n", ms(30)), "BM\n0Ee\n\n");
  EXPECT_EQ(h.send("MD0044072501000\n", ms(40)), "MD0044072501000\n0Ee\n\n");
  EXPECT_EQ(h.send("TM0\n", ms(50)), "TM0\n02R\n\n");  // already in adjust mode
  EXPECT_EQ(h.send("TM2\n", ms(60)), "TM2\n00P\n\n");
  EXPECT_EQ(h.send("TM2\n", ms(70)), "TM2\n03S\n\n");  // already out
  EXPECT_EQ(h.send("TM1\n", ms(80)), "TM1\n04T\n\n");  // time while not in adjust mode
  EXPECT_EQ(h.send("QT\n", ms(90)), "QT\n00P\n\n");
  h.at(ms(1'000));
  EXPECT_TRUE(h.scans.empty());
}

TEST(UrgModel, LaserStateAndGd) {
  Host h;
  EXPECT_EQ(h.send("GD0044072501\n", ms(0)), "GD0044072501\n10Q\n\n");  // laser off (A3)
  EXPECT_EQ(h.send("BM\n", ms(10)), "BM\n00P\n\n");
  EXPECT_EQ(h.send("BM\n", ms(20)), "BM\n02R\n\n");  // already on
  h.send("GD0044072501\nGS0044072510\n", ms(550));
  ASSERT_EQ(h.scans.size(), 2u);
  EXPECT_EQ(h.scans[0].sensor_ms, 400u);  // the latest completed revolution
  EXPECT_EQ(h.scans[0].count, 682);
  EXPECT_EQ(h.scans[1].count, 682);
  EXPECT_EQ(h.scans[1].ranges_mm[681], 1500);
  h.send("QT\n", ms(600));
  EXPECT_FALSE(h.model.laser_on());
  EXPECT_EQ(h.send("GS0044072501\n", ms(700)), "GS0044072501\n10Q\n\n");
}

TEST(UrgModel, SettingsCommands) {
  Host h;
  EXPECT_EQ(h.send("SS115200\n", ms(0)), "SS115200\n00P\n\n");
  EXPECT_EQ(h.model.bit_rate(), 115200u);
  EXPECT_EQ(h.send("SS115200\n", ms(1)), "SS115200\n03S\n\n");
  EXPECT_EQ(h.send("SS123456\n", ms(2)), "SS123456\n02R\n\n");
  EXPECT_EQ(h.send("CR05\n", ms(3)), "CR05\n00P\n\n");
  EXPECT_EQ(h.model.motor_speed(), 5);
  EXPECT_EQ(h.send("CR99\n", ms(4)), "CR99\n00P\n\n");
  EXPECT_EQ(h.model.motor_speed(), 0);
  EXPECT_EQ(h.send("HS1\n", ms(5)), "HS1\n00P\n\n");
  EXPECT_EQ(h.model.sensitivity(), 1);
  EXPECT_EQ(h.send("HS1\n", ms(6)), "HS1\n02R\n\n");
}

TEST(UrgModel, RequestErrorsAndTerminators) {
  Host h;
  EXPECT_EQ(h.send("MD0725004401000\n", ms(0)), "MD0725004401000\n05U\n\n");
  EXPECT_EQ(h.send("QT;0123456789abcdefg\n", ms(1)), "QT;0123456789abcdefg\n0Gg\n\n");
  EXPECT_EQ(h.send("QT;a-b\n", ms(2)), "QT;a-b\n0Hh\n\n");
  EXPECT_EQ(h.send("XY\n", ms(3)), "XY\n0Ee\n\n");
  // CR, LF and CR LF all end a request; empty lines are ignored; tags are echoed (A10).
  EXPECT_EQ(h.send("QT;a\r\n\n\rBM;b\rQT\n", ms(4)), "QT;a\n00P\n\nBM;b\n00P\n\nQT\n00P\n\n");
  EXPECT_FALSE(h.model.streaming());
  EXPECT_FALSE(h.model.laser_on());
  EXPECT_EQ(h.parser.stats().errors(), 0u);
}

TEST(UrgModel, IdentityReplies) {
  Host h;
  const std::string pp = h.send("PP\n", ms(0));
  EXPECT_EQ(pp.substr(0, 18), "PP\n00P\nMODL:URG-04");
  EXPECT_NE(pp.find("AMAX:725;o\n"), std::string::npos);
  const std::string vv = h.send("VV\n", ms(1));
  EXPECT_NE(vv.find("SERI:H0614967;V\n"), std::string::npos);
  h.send("BM\nII\n", ms(2));
  ASSERT_TRUE(h.vv);
  EXPECT_EQ(h.vv->product, "SOKUIKI Sensor URG-04LX");
  ASSERT_TRUE(h.ii);
  EXPECT_TRUE(h.ii->laser_on());
  EXPECT_EQ(h.ii->time, "000002");
  EXPECT_EQ(h.parser.stats().errors() + h.parser.stats().sum_warnings, 0u);
}

// ----- fault knobs: each must be visible to the host ------------------------------------------

TEST(UrgModelFaults, EveryNthStreamedScanGetsABadSum) {
  Host h;
  h.model.faults().bad_scan_sum_every_nth = 5;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(2'000));  // 20 scans: the 5th, 10th, 15th and 20th are corrupted, one line each
  EXPECT_EQ(h.model.stats().scan_replies, 20u);
  EXPECT_EQ(h.model.stats().bad_sums_injected, 4u);
  EXPECT_EQ(h.parser.stats().bad_sum, 4u);
  EXPECT_EQ(h.failed_scans(), 4u);
  EXPECT_EQ(h.scans.size(), 16u);
}

TEST(UrgModelFaults, EveryNthCountsSingleAndStreamedScansTogether) {
  Host h;
  h.model.faults().bad_scan_sum_every_nth = 2;
  h.send("BM\n", ms(0));
  // Three single scans (GD, GS, GD): the 2nd is corrupted.
  h.send("GD0044072501\n", ms(250));
  h.send("GS0044072501\n", ms(350));
  h.send("GD0044072501\n", ms(450));
  ASSERT_EQ(h.scan_errors.size(), 3u);
  EXPECT_EQ(h.scan_errors[0], DecodeError::kNone);
  EXPECT_EQ(h.scan_errors[1], DecodeError::kNotIntact);
  EXPECT_EQ(h.scan_errors[2], DecodeError::kNone);
  // Then four streamed ones: the count goes on (4th and 6th replies), it does not restart.
  h.send("MD0044072501004\n", ms(500));
  h.at(ms(1'100));
  ASSERT_EQ(h.scan_errors.size(), 7u);
  EXPECT_EQ(h.scan_errors[3], DecodeError::kNotIntact);
  EXPECT_EQ(h.scan_errors[4], DecodeError::kNone);
  EXPECT_EQ(h.scan_errors[5], DecodeError::kNotIntact);
  EXPECT_EQ(h.scan_errors[6], DecodeError::kNone);
  EXPECT_EQ(h.model.stats().scan_replies, 7u);
  EXPECT_EQ(h.model.stats().scan_blocks, 4u);
  EXPECT_EQ(h.model.stats().bad_sums_injected, 3u);
  EXPECT_EQ(h.parser.stats().bad_sum, 3u);
}

TEST(UrgModel, NulBytesBeforeACommandAreSkipped) {
  // urg_node's switch to SCIP 2.0: a NUL, then the command (model choice: UrgModel).
  Host h(UrgModelConfig{});
  using namespace std::string_literals;
  EXPECT_EQ(h.send("\0SCIP2.0\n"s, ms(0)), "SCIP2.0\n0\n\n");
  EXPECT_TRUE(h.model.scip2());
  EXPECT_EQ(h.send("\0\0VV\n"s, ms(1)).substr(0, 7), "VV\n00P\n");
  ASSERT_TRUE(h.vv);
  // A line of NULs only is no request: no reply, not counted.
  const auto requests = h.model.stats().requests;
  EXPECT_EQ(h.send("\0\0\n"s, ms(2)), "");
  EXPECT_EQ(h.model.stats().requests, requests);
  EXPECT_EQ(h.parser.stats().errors(), 0u);
  // Only leading ones: a NUL inside a command is still part of it (echoed, refused as such).
  const std::string inner = h.send("Q\0T\n"s, ms(3));
  EXPECT_EQ(inner.substr(0, 4), "Q\0T\n"s);
  EXPECT_NE(inner.substr(4, 3), "00P");
}

TEST(UrgModelFaults, RandomBadDataSum) {
  Host h;
  h.model.faults().bad_data_sum_probability = 0.01;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(5'000));
  EXPECT_GT(h.model.stats().bad_sums_injected, 0u);
  EXPECT_EQ(h.parser.stats().bad_sum, h.model.stats().bad_sums_injected);
  EXPECT_EQ(h.scans.size() + h.failed_scans(), 50u);
  EXPECT_GT(h.failed_scans(), 0u);
}

TEST(UrgModelFaults, DroppedBytes) {
  Host h;
  // 2137 bytes per block: (1 − 1e-4)^2137 ≈ 81 % of the blocks lose nothing.
  h.model.faults().drop_byte_probability = 0.0001;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(10'000));
  EXPECT_GT(h.model.stats().bytes_dropped, 0u);
  EXPECT_LT(h.scans.size(), 100u);
  EXPECT_GT(h.parser.stats().errors() + h.failed_scans(), 0u);
  // The stream recovers: most scans still arrive intact.
  EXPECT_GT(h.scans.size(), 60u);
  for (const LaserScan& s : h.scans) EXPECT_EQ(s.ranges_mm[0], 1500);
}

TEST(UrgModelFaults, GarbageLines) {
  Host h;
  h.model.faults().garbage_probability = 0.3;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(5'000));
  EXPECT_GT(h.model.stats().garbage_lines_injected, 5u);
  EXPECT_EQ(h.parser.stats().garbage_lines, h.model.stats().garbage_lines_injected);
  EXPECT_EQ(h.scans.size(), 50u);  // noise between replies costs no scan
}

TEST(UrgModelFaults, OverlongGarbage) {
  Host h;
  h.model.faults().garbage_probability = 0.3;
  h.model.faults().garbage_max_chars = 400;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(5'000));
  EXPECT_GT(h.parser.stats().overlong_lines, 0u);
  EXPECT_EQ(h.parser.stats().garbage_lines + h.parser.stats().overlong_lines,
            h.model.stats().garbage_lines_injected);
  EXPECT_EQ(h.scans.size(), 50u);
}

TEST(UrgModelFaults, TruncatedBlocks) {
  Host h;
  h.model.faults().truncate_probability = 0.2;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(10'000));
  EXPECT_GT(h.model.stats().blocks_truncated, 0u);
  EXPECT_EQ(h.failed_scans(), h.model.stats().blocks_truncated);
  EXPECT_EQ(h.scans.size() + h.failed_scans(), 100u);
}

TEST(UrgModelFaults, WrongSerialSumIsAWarning) {
  Host h;
  h.model.faults().wrong_serial_sum = true;
  h.send("VV\n", ms(0));
  EXPECT_EQ(h.parser.stats().sum_warnings, 1u);
  EXPECT_EQ(h.parser.stats().bad_sum, 0u);
  ASSERT_TRUE(h.vv);
  EXPECT_EQ(h.vv->serial, "H0614967");
}

TEST(UrgModelFaults, VvWithAnExtraLine) {
  Host h;
  h.model.faults().vv_extra_line = true;
  const std::string vv = h.send("VV\n", ms(1));
  const std::string extra = "SERI:H0614967;V\n" + std::string(kVvExtraLine) + "\n\n";
  EXPECT_NE(vv.find(extra), std::string::npos) << vv;
  // The host parser reads it as one more VV line with a wrong sum: a warning, the fields stand.
  EXPECT_EQ(h.parser.stats().sum_warnings, 1u);
  ASSERT_TRUE(h.vv);
  EXPECT_EQ(h.vv->serial, "H0614967");
  // And the next reply is read as its own.
  EXPECT_EQ(h.send("QT\n", ms(2)), "QT\n00P\n\n");
  EXPECT_EQ(h.echoes.back(), "QT");
}

TEST(UrgModelFaults, HardwareErrorStatus) {
  Host h;
  h.send("MD0044072501000\n", ms(0));
  h.at(ms(250));
  EXPECT_EQ(h.scans.size(), 2u);
  h.model.faults().hardware_error_status = 55;
  h.at(ms(550));
  EXPECT_EQ(h.scans.size(), 2u);
  EXPECT_EQ(h.parser.stats().hardware_errors, 3u);
  EXPECT_EQ(h.statuses.back(), "55");
  EXPECT_EQ(Status::from(h.statuses.back()).classify(), StatusClass::kHardwareError);
  EXPECT_EQ(h.send("QT\nBM\n", ms(560)).substr(8), "BM\n01Q\n\n");  // BM 01: laser malfunction
  h.model.faults().hardware_error_status = 0;
  EXPECT_EQ(h.send("BM\n", ms(570)), "BM\n00P\n\n");
}

TEST(UrgModelFaults, Silence) {
  Host h;
  h.send("MD0044072501000\n", ms(0));
  h.model.faults().silent = true;
  EXPECT_EQ(h.at(ms(1'000)), "");
  EXPECT_EQ(h.send("QT\n", ms(1'010)), "");  // not heard either
  EXPECT_GT(h.model.stats().silent_bytes_suppressed, 0u);
  h.model.faults().silent = false;
  EXPECT_NE(h.send("QT\n", ms(1'020)).find("QT\n00P\n\n"), std::string::npos);
}

TEST(UrgModelFaults, DeterministicPerSeed) {
  auto run = [](std::uint64_t seed) {
    UrgModelConfig cfg = Host::scip2_config();
    cfg.seed = seed;
    Host h(cfg);
    h.model.faults().bad_data_sum_probability = 0.02;
    h.model.faults().drop_byte_probability = 0.0005;
    h.model.faults().garbage_probability = 0.1;
    h.model.faults().truncate_probability = 0.1;
    std::string all = h.send("MD0044072501000\n", ms(0));
    all += h.at(ms(3'000));
    return all;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace eyecontact::scip
