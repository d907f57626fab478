// PtuModel, driven and observed only through bytes: the device side as the emulator uses it,
// the host side (ReplyParser) as the driver will (docs/protocols.md B3–B9 and Part C).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "eyecontact/devices/ptu/host_codec.hpp"
#include "eyecontact/devices/ptu/model.hpp"

namespace eyecontact::ptu {
namespace {

using namespace std::chrono_literals;

constexpr Nanos kModelStep = 1ms;

// A model plus the driver's parser on the other end of the "wire".
struct Rig {
  explicit Rig(Params p = quiet_params(), Faults f = {}) : model(std::move(p), std::move(f)) {}

  // Echo off + terse, so tests can compare bytes without the factory chatter.
  static Params quiet_params() {
    Params p;
    p.factory_echo = false;
    p.factory_feedback = Feedback::kTerse;
    return p;
  }

  // Sends bytes at the current time and returns what came back, raw.
  std::string send_raw(std::string_view bytes) {
    model.receive(bytes, t);
    return model.take_output();
  }
  std::vector<Reply> send(std::string_view bytes) { return parser.feed(send_raw(bytes)); }
  // One command, expecting exactly one success with a number.
  double query(std::string_view bytes) {
    const auto rs = send(bytes);
    EXPECT_EQ(rs.size(), 1U) << bytes;
    if (rs.empty() || !rs[0].value) return std::nan("");
    return *rs[0].value;
  }
  // Advances in small steps, collecting replies; stops early once `until` says so.
  std::vector<Reply> run_for(Nanos d, const std::function<bool(const Reply&)>& until = {}) {
    std::vector<Reply> got;
    const Nanos end = t + d;
    while (t < end) {
      t += kModelStep;
      model.advance(t);
      const auto rs = parser.feed(model.take_output());
      for (const auto& r : rs) {
        got.push_back(r);
        if (until && until(r)) return got;
      }
    }
    return got;
  }

  PtuModel model;
  ReplyParser parser;
  Nanos t{0};
};

bool is_success(const Reply& r) { return r.kind == ReplyKind::kSuccess; }

// ---- Factory state, echo and feedback (B3) -----------------------------------------------------

TEST(PtuModel, FactoryStateIsEchoOnAndVerbose) {
  Rig rig{Params{}};
  EXPECT_EQ(rig.send_raw("pp "), "pp * Current Pan position is 0\r\n");
  EXPECT_EQ(rig.send_raw("ed "), "ed *\r\n");
  EXPECT_EQ(rig.send_raw("pp "), "* Current Pan position is 0\r\n");
  EXPECT_EQ(rig.send_raw("ft "), "*\r\n");
  EXPECT_EQ(rig.send_raw("pp "), "* 0\r\n");
  EXPECT_EQ(rig.send_raw("ee "), "*\r\n");
  EXPECT_EQ(rig.send_raw("tp "), "tp * 0\r\n");
}

TEST(PtuModel, EchoReproducesTheIndiCaptures) {
  Params p = Rig::quiet_params();
  p.factory_echo = true;
  Rig rig{p};
  EXPECT_EQ(rig.send_raw("PP\r"), "PP\r\n* 0\r\n");  // CR delimiter echoed as CR LF
  EXPECT_EQ(rig.send_raw("PP TP\r\n"), "PP * 0\r\nTP\r\n* 0\r\n");
  EXPECT_EQ(rig.send_raw("ED FT I CI\r\n"), "ED *\r\n*\r\n*\r\n*\r\n");  // only ED echoed
  EXPECT_FALSE(rig.model.echo());
}

TEST(PtuModel, FeedbackModesForResolution) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("pr "), "* 185.1428\r\n");
  EXPECT_EQ(rig.send_raw("fv tr "), "*\r\n* 185.1428 seconds arc per Tilt position\r\n");
  EXPECT_EQ(rig.send_raw("f "), "* ASCII verbose mode\r\n");
  EXPECT_EQ(rig.send_raw("ft f "), "*\r\n* ASCII terse mode\r\n");
  EXPECT_EQ(rig.send_raw("v "),
            "* Pan-Tilt Controller v2.12.1d1(C14/E), (C)2003 Directed Perception, Inc., All "
            "Rights Reserved\r\n");
}

TEST(PtuModel, UnknownCommandsAndBadValuesAreRefused) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("xyz "), "! Illegal command\r\n");
  EXPECT_EQ(rig.send_raw("pr5 "), "! Illegal argument\r\n");
  EXPECT_EQ(rig.send_raw("pp12q "), "! Illegal argument\r\n");
  EXPECT_EQ(rig.send_raw("PP10 tP-5 "), "*\r\n*\r\n");  // case-insensitive, B2
  EXPECT_EQ(rig.model.stats().errors_sent, 3U);
}

// ---- Limits (B4, B5) ---------------------------------------------------------------------------

TEST(PtuModel, PositionAndSpeedLimitsAreRefusedWithTheManualsWording) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("pp3091 "), "! Maximum allowable Pan position is 3090\r\n");
  EXPECT_EQ(rig.send_raw("pp-3091 "), "! Minimum allowable Pan position is -3090\r\n");
  EXPECT_EQ(rig.send_raw("tp605 "), "! Maximum allowable Tilt position is 604\r\n");
  EXPECT_EQ(rig.send_raw("tp-908 "), "! Minimum allowable Tilt position is -907\r\n");
  EXPECT_EQ(rig.send_raw("ps2903 "), "! Pan speed cannot exceed 2902 positions/sec\r\n");
  EXPECT_EQ(rig.send_raw("ts2903 "), "! Tilt speed cannot exceed 2902 positions/sec\r\n");
  EXPECT_EQ(rig.send_raw("ps30 "), "! Motor speed cannot be less than 31 pos/sec\r\n");
  EXPECT_EQ(rig.send_raw("po3091 "), "! Maximum allowable Pan position is 3090\r\n");
  rig.run_for(2s);
  EXPECT_EQ(rig.query("pp "), 0.0);  // refused commands are not executed
  EXPECT_EQ(rig.query("ps "), 1000.0);
  EXPECT_EQ(rig.send_raw("pp3090 ps2902 ps31 "), "*\r\n*\r\n*\r\n");  // the bounds themselves
  EXPECT_EQ(rig.query("ps "), 31.0);
  EXPECT_EQ(rig.query("po "), 3090.0);
}

TEST(PtuModel, LimitQueriesAnswerWhatTheUnitFoundAtReset) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("pn px tn tx pu pl tu tl pb pa "),
            "* -3090\r\n* 3090\r\n* -907\r\n* 604\r\n* 2902\r\n* 31\r\n* 2902\r\n* 31\r\n"
            "* 1000\r\n* 2000\r\n");
  EXPECT_EQ(rig.send_raw("l fv l "),
            "* ENABLED\r\n*\r\n* Limit bounds are ENABLED (soft limits enabled)\r\n");
}

TEST(PtuModel, DisabledLimitsRunIntoTheHardStopAndReportAsync) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("pp3500 "), "! Maximum allowable Pan position is 3090\r\n");
  EXPECT_EQ(rig.send_raw("ld pp3500 "), "*\r\n*\r\n");
  rig.run_for(10s);
  const double stop = kD46PanMaxPos + rig.model.params().pan.hard_stop_margin_pos;
  EXPECT_NEAR(rig.model.position_pos(Axis::kPan), stop, 1e-6);
  EXPECT_FALSE(rig.model.moving(Axis::kPan));
  // The `!P` has no line end: it prefixes the next reply (`!P* 3120`), and both parse.
  const auto rs = rig.send("pp ");
  ASSERT_EQ(rs.size(), 2U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kLimitHit);
  EXPECT_TRUE(rs[0].axes.pan);
  EXPECT_EQ(rs[1].value, stop);
  EXPECT_EQ(rig.parser.counters().limit_hits_pan, 1U);
  EXPECT_EQ(rig.parser.counters().limit_hits_tilt, 0U);
}

// ---- Motion (B6, B9) ---------------------------------------------------------------------------

TEST(PtuModel, TrapezoidalMoveTimingMatchesTheAnalyticProfile) {
  // 1000 pos at 1000 pos/s with 2000 pos/s², starting from rest (base 0): 0.5 + 0.5 + 0.5 s.
  Rig rig;
  EXPECT_EQ(rig.send_raw("pb0 ps1000 pa2000 pp1000 a "), "*\r\n*\r\n*\r\n*\r\n");
  const Nanos start = rig.t;
  const auto rs = rig.run_for(5s, is_success);
  ASSERT_FALSE(rs.empty());
  EXPECT_NEAR(to_seconds(rig.t - start), 1.5, to_seconds(kModelStep));
  EXPECT_EQ(rig.query("pp "), 1000.0);
}

TEST(PtuModel, MoveWithTheManualsBaseSpeedAndPositionWhileMoving) {
  Rig rig;  // base 1000 = speed 1000: constant speed, 1 s for 1000 positions
  rig.send_raw("pp1000 ");
  rig.run_for(400ms);
  EXPECT_NEAR(rig.query("pp "), 400.0, 1.0);  // PP answers the current, moving position
  EXPECT_EQ(rig.query("po "), 1000.0);        // PO answers the desired one
  EXPECT_NEAR(rig.query("pd "), 1000.0, 1.0); // PD answers the current speed
  rig.send_raw("a ");
  rig.run_for(2s, is_success);
  EXPECT_NEAR(to_seconds(rig.t), 1.0, to_seconds(kModelStep));
}

TEST(PtuModel, OffsetIsRelativeToTheCurrentPosition) {
  Rig rig;
  rig.send_raw("pp1000 a ");
  rig.run_for(3s, is_success);
  EXPECT_EQ(rig.send_raw("po-1500 "), "*\r\n");  // "PO1500 = 1500 positions from current"
  EXPECT_EQ(rig.query("po "), -500.0);
  rig.run_for(3s);
  EXPECT_EQ(rig.query("pp "), -500.0);
}

TEST(PtuModel, AwaitHoldsTheChannelUntilMotionEnds) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("pp2000 a pp "), "*\r\n");  // `pp ` waits behind `a `
  EXPECT_TRUE(rig.model.awaiting());
  rig.run_for(1s);
  EXPECT_TRUE(rig.model.awaiting());
  std::string out;
  for (int i = 0; i < 3000 && out.empty(); ++i) {
    rig.t += kModelStep;
    rig.model.advance(rig.t);
    out = rig.model.take_output();
  }
  EXPECT_EQ(out, "*\r\n* 2000\r\n");  // then the held query runs, answering the end position
  EXPECT_FALSE(rig.model.awaiting());
  EXPECT_EQ(rig.send_raw("a "), "*\r\n");  // nothing moving: `A` answers at once
}

TEST(PtuModel, SlavedModeQueuesUntilAwait) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("s pp500 tp-300 "), "*\r\n*\r\n*\r\n");
  rig.run_for(1s);
  EXPECT_EQ(rig.query("pp "), 0.0);   // stored, not executed (B6)
  EXPECT_EQ(rig.query("po "), 500.0); // but desired
  rig.send_raw("a ");
  EXPECT_TRUE(rig.model.moving(Axis::kPan));
  EXPECT_TRUE(rig.model.moving(Axis::kTilt));  // both axes start together
  const auto rs = rig.run_for(3s, is_success);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rig.query("pp "), 500.0);
  EXPECT_EQ(rig.query("tp "), -300.0);
  // Back to immediate: moves start on receipt.
  rig.send_raw("i pp100 ");
  EXPECT_TRUE(rig.model.moving(Axis::kPan));
}

TEST(PtuModel, ImmediateTargetsAreReplacedOnTheFly) {
  Rig rig;
  rig.send_raw("pp3000 ");
  rig.run_for(500ms);
  rig.send_raw("pp-200 a ");
  rig.run_for(10s, is_success);
  EXPECT_EQ(rig.query("pp "), -200.0);
}

TEST(PtuModel, HaltDecelerates) {
  Rig rig;
  rig.send_raw("pb0 pp3000 tp600 ");
  rig.run_for(1s);
  const double p_halt = rig.model.position_pos(Axis::kPan);
  EXPECT_EQ(rig.send_raw("hp "), "*\r\n");
  EXPECT_TRUE(rig.model.moving(Axis::kPan));  // braking, not a dead stop
  rig.run_for(2s);
  const double p_end = rig.model.position_pos(Axis::kPan);
  EXPECT_GT(p_end, p_halt);
  EXPECT_LT(p_end, 3000.0);
  EXPECT_EQ(rig.query("tp "), 600.0);  // HP leaves tilt alone
  rig.send_raw("pp3000 tp-600 ");
  rig.run_for(300ms);
  rig.send_raw("h ");
  rig.run_for(2s);
  EXPECT_FALSE(rig.model.moving(Axis::kPan));
  EXPECT_FALSE(rig.model.moving(Axis::kTilt));
  EXPECT_GT(rig.model.position_pos(Axis::kTilt), -600.0);
}

TEST(PtuModel, SpeedChangesOnTheFly) {
  Rig rig;
  rig.send_raw("pp3000 ");
  rig.run_for(200ms);
  rig.send_raw("ps2000 ");
  rig.run_for(1s);
  EXPECT_NEAR(rig.model.velocity_pos_s(Axis::kPan), 2000.0, 1.0);
  rig.send_raw("pd-1000 ");  // delta speed (PTU-D300 manual p. 22)
  EXPECT_EQ(rig.query("ps "), 1000.0);
  rig.run_for(600ms);
  EXPECT_NEAR(rig.model.velocity_pos_s(Axis::kPan), 1000.0, 1.0);
}

TEST(PtuModel, PureVelocityModeRunsUntilSpeedZeroOrTheLimit) {
  Rig rig;
  EXPECT_EQ(rig.send_raw("cv ps-500 "), "*\r\n*\r\n");
  rig.run_for(1s);
  EXPECT_NEAR(rig.model.velocity_pos_s(Axis::kPan), -500.0, 1e-6);
  rig.send_raw("ps0 ");
  rig.run_for(1s);
  EXPECT_FALSE(rig.model.moving(Axis::kPan));
  rig.send_raw("ps2902 ");
  rig.run_for(10s);
  EXPECT_EQ(rig.query("pp "), 3090.0);  // stops at the soft limit
  EXPECT_EQ(rig.send_raw("c "), "* Pure velocity control mode\r\n");
}

// ---- Reset and power-up (B3, B7) ---------------------------------------------------------------

TEST(PtuModel, ResetIsSilentForItsDurationThenPrintsTheResetReply) {
  Params p = Rig::quiet_params();
  p.reset_duration = 3s;
  Rig rig{p};
  rig.send_raw("pp1000 ");
  rig.run_for(2s);
  EXPECT_EQ(rig.send_raw("r "), "");
  EXPECT_TRUE(rig.model.homing());
  EXPECT_EQ(rig.send_raw("pp "), "");  // no replies while homing
  EXPECT_GT(rig.model.stats().bytes_ignored, 0U);
  const Nanos start = rig.t;
  const auto rs = rig.run_for(5s, [](const Reply& r) { return r.kind == ReplyKind::kResetComplete; });
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().kind, ReplyKind::kResetComplete);
  EXPECT_EQ(rs.size(), 1U);
  EXPECT_NEAR(to_seconds(rig.t - start), 3.0, to_seconds(kModelStep));
  EXPECT_EQ(rig.query("pp "), 0.0);
}

TEST(PtuModel, ResetReplyBytesAndResetModes) {
  Params p = Rig::quiet_params();
  p.reset_duration = 1s;
  PtuModel m{p};
  m.receive("r ", 0s);
  m.advance(1s);
  EXPECT_EQ(m.take_output(), "!T!T!P!P*\r\n");
  m.receive("rp r ", 2s);
  m.advance(3s);
  EXPECT_EQ(m.take_output(), "*\r\n!P!P*\r\n");
  m.receive("rd r ", 4s);
  EXPECT_EQ(m.take_output(), "*\r\n*\r\n");  // reset disabled: answered at once
}

TEST(PtuModel, PowerUpCalibrationAndBanner) {
  Params p = Rig::quiet_params();
  p.power_up_homing = 4s;
  p.power_up_banner = true;
  Rig rig{p};
  EXPECT_TRUE(rig.model.homing());
  rig.parser.feed(rig.model.take_output());
  EXPECT_EQ(rig.send_raw("pp "), "");  // a driver talking during power-up gets nothing (C #11)
  rig.run_for(5s);
  // `### PAN-TILT CONTROLLER`, the version line and `Initializing...*` are not replies.
  EXPECT_EQ(rig.parser.counters().garbage_lines, 3U);
  EXPECT_EQ(rig.parser.counters().successes, 0U);
  EXPECT_FALSE(rig.model.homing());
  EXPECT_EQ(rig.query("pp "), 0.0);
}

TEST(PtuModel, InputDuringHomingIsDiscardedNeverQueued) {
  // What the emulator does with bytes that arrive while the unit homes (model choice, documented
  // in model.hpp, `eyecontact emulate ptu --help` and docs/protocols.md B9): they are dropped
  // as they come — no echo, no reply, nothing run later.
  Params p;  // factory echo on: not even the echo comes back
  p.power_up_homing = 2s;
  p.reset_duration = 1s;
  Rig rig{p};
  ASSERT_TRUE(rig.model.homing());
  EXPECT_EQ(rig.send_raw("pp500 "), "");
  EXPECT_EQ(rig.model.stats().bytes_ignored, 6U);
  // A command cut by the end of homing loses its head; the tail is read on its own.
  rig.run_for(1900ms);
  EXPECT_EQ(rig.send_raw("tp3"), "");
  EXPECT_TRUE(rig.run_for(200ms).empty()) << "nothing comes out when homing ends (no banner)";
  EXPECT_FALSE(rig.model.homing());
  EXPECT_EQ(rig.model.stats().bytes_ignored, 9U);
  // Echoed (echo is on again) and refused: '00' is no command.
  EXPECT_EQ(rig.send_raw("00 "), "00 ! Illegal command\r\n");
  // The move sent while homing never happened, neither did the cut one.
  rig.run_for(1s);
  EXPECT_EQ(rig.model.position_pos(Axis::kPan), 0.0);
  EXPECT_EQ(rig.model.position_pos(Axis::kTilt), 0.0);
  // `R`: the rest of its own line and everything sent before `!T!T!P!P*` are dropped too.
  rig.send_raw("ed ft ");
  rig.parser.feed(rig.model.take_output());
  const auto before = rig.model.stats().bytes_ignored;
  EXPECT_EQ(rig.send_raw("r pp700 "), "");
  EXPECT_EQ(rig.send_raw("tp-200 "), "");
  EXPECT_EQ(rig.model.stats().bytes_ignored, before + 6 + 7);
  const auto rs =
      rig.run_for(2s, [](const Reply& r) { return r.kind == ReplyKind::kResetComplete; });
  ASSERT_EQ(rs.size(), 1U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kResetComplete);
  EXPECT_TRUE(rig.run_for(1s).empty()) << "no late replies for the dropped commands";
  EXPECT_EQ(rig.query("pp "), 0.0);
  EXPECT_EQ(rig.query("tp "), 0.0);
}

// ---- Settings (D46-25) -------------------------------------------------------------------------

TEST(PtuModel, SaveRestoreAndFactoryDefaults) {
  Rig rig;
  rig.send_raw("ps1500 ds ps800 dr ");
  EXPECT_EQ(rig.query("ps "), 1500.0);
  rig.send_raw("df ");
  EXPECT_EQ(rig.query("ps "), 1000.0);
  EXPECT_EQ(rig.model.stats().eeprom_writes, 1U);
  // Echo is part of the saved state too.
  rig.send_raw("ee ds ed ");
  EXPECT_FALSE(rig.model.echo());
  EXPECT_EQ(rig.send_raw("dr "), "*\r\n");
  EXPECT_TRUE(rig.model.echo());
  EXPECT_EQ(rig.model.stats().eeprom_writes, 2U);
}

// ---- Fault knobs, observed from the host side (B9, Part C) -------------------------------------

TEST(PtuModel, GarbageLinesAreCountedAndRepliesSurvive) {
  Faults f;
  f.garbage_line_probability = 1.0;
  Rig rig{Rig::quiet_params(), f};
  for (int i = 0; i < 10; ++i) rig.send("pp ");
  EXPECT_EQ(rig.parser.counters().garbage_lines, 10U);
  EXPECT_EQ(rig.parser.counters().successes, 10U);
}

TEST(PtuModel, DroppedBytesShowAsLostOrBrokenReplies) {
  Faults f;
  f.drop_byte_probability = 0.2;
  Rig rig{Rig::quiet_params(), f};
  int intact = 0;
  for (int i = 0; i < 200; ++i) {
    for (const auto& r : rig.send("pn ")) intact += r.kind == ReplyKind::kSuccess && r.value == -3090.0;
  }
  EXPECT_LT(intact, 200);
  EXPECT_GT(intact, 0);
  EXPECT_GT(rig.model.stats().bytes_dropped, 0U);
  EXPECT_LT(rig.parser.counters().successes, 200U);
}

TEST(PtuModel, FaultsReplayFromTheSeed) {
  const auto run = [](std::uint64_t seed) {
    Faults f;
    f.seed = seed;
    f.drop_byte_probability = 0.1;
    f.garbage_line_probability = 0.1;
    PtuModel m{Rig::quiet_params(), f};
    for (int i = 0; i < 50; ++i) m.receive("pp tp ", Nanos{i});
    return m.take_output();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(PtuModel, SilenceStopsAllAnswers) {
  Rig rig;
  rig.model.faults().silent = true;
  for (int i = 0; i < 5; ++i) rig.send("pp ");
  rig.run_for(1s);
  EXPECT_EQ(rig.parser.counters().successes + rig.parser.counters().garbage_lines, 0U);
  rig.model.faults().silent = false;
  EXPECT_EQ(rig.query("pp "), 0.0);
  EXPECT_EQ(rig.parser.counters().successes, 1U);
}

TEST(PtuModel, StartupBusyAnswersWithErrors) {
  Params p = Rig::quiet_params();
  p.power_up_homing = 2s;
  Faults f;
  f.startup_busy = true;
  Rig rig{p, f};
  rig.send("pp tp ");
  EXPECT_EQ(rig.parser.counters().failures, 2U);
  EXPECT_EQ(rig.parser.counters().failures_by_kind[static_cast<std::size_t>(DeviceError::kBusy)],
            2U);
  rig.run_for(3s);
  EXPECT_EQ(rig.query("pp "), 0.0);
}

TEST(PtuModel, UnsolicitedLineAppearsOnceAtItsTime) {
  Faults f;
  f.unsolicited_after = 2s;
  Rig rig{Rig::quiet_params(), f};
  rig.run_for(1900ms);
  EXPECT_EQ(rig.parser.counters().garbage_lines, 0U);
  const auto rs = rig.run_for(200ms);
  ASSERT_EQ(rs.size(), 1U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kUnsolicited);
  EXPECT_EQ(rs[0].text, "independent (default) speed control mode");
  rig.run_for(2s);
  EXPECT_EQ(rig.parser.counters().garbage_lines, 1U);
  EXPECT_EQ(rig.query("pp "), 0.0);  // and the next reply is not mistaken for it
}

// ---- A driver's bring-up dialogue (B8) ---------------------------------------------------------

TEST(PtuModel, DriverBringUpDialogueParsesIntoNumbers) {
  const std::vector<double> expected{185.1428, 185.1428, -3090, 3090, -907, 604,
                                     31,       2902,     31,    2902};
  const std::string queries = "pr tr pn px tn tx pl pu tl tu ";
  // One command at a time, from the factory state (echo on, verbose) after `ft ed`.
  {
    Rig rig{Params{}};
    EXPECT_EQ(rig.send("ft ").size(), 1U);
    EXPECT_EQ(rig.send("ed ").size(), 1U);
    std::vector<double> got;
    for (std::size_t i = 0; i < queries.size(); i += 3) {
      got.push_back(rig.query(std::string_view(queries).substr(i, 3)));
    }
    EXPECT_EQ(got, expected);
    EXPECT_EQ(rig.parser.counters().echo_lines, 2U);  // `ft` and `ed` came back echoed
    EXPECT_EQ(rig.parser.counters().garbage_lines, 0U);
  }
  // Pipelined in one write, the answer fed to the parser byte by byte, in verbose with echo on:
  // the first-number rule still yields the same values.
  {
    PtuModel m{Params{}};
    m.receive(queries, 0s);
    const std::string out = m.take_output();
    ReplyParser p;
    std::vector<Reply> rs;
    for (const char c : out) p.feed(std::string_view(&c, 1), rs);
    std::vector<double> got;
    for (const auto& r : rs) {
      ASSERT_EQ(r.kind, ReplyKind::kSuccess);
      got.push_back(r.value.value_or(std::nan("")));
    }
    EXPECT_EQ(got, expected);
    EXPECT_EQ(p.counters().echo_lines, 10U);
  }
}

}  // namespace
}  // namespace eyecontact::ptu
