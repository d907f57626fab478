// Device-side (emulator) command tokenizer and reply formatter (docs/protocols.md B2, B3, B5, B9).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "eyecontact/devices/ptu/device_codec.hpp"
#include "eyecontact/devices/ptu/host_codec.hpp"

namespace eyecontact::ptu {
namespace {

std::vector<DeviceCommand> tokenize(std::string_view bytes) {
  CommandTokenizer tok;
  std::vector<DeviceCommand> out;
  for (const char c : bytes) {
    if (auto cmd = tok.push(c)) out.push_back(*cmd);
  }
  return out;
}

TEST(PtuDeviceCodec, TokenValuesAndCase) {
  auto c = parse_command_token("PP1000");
  EXPECT_EQ(c.status, TokenStatus::kOk);
  EXPECT_EQ(c.op, Op::kPanPosition);
  EXPECT_EQ(c.value, 1000);
  c = parse_command_token("tp-200");
  EXPECT_EQ(c.op, Op::kTiltPosition);
  EXPECT_EQ(c.value, -200);
  c = parse_command_token("pP+5");
  EXPECT_EQ(c.op, Op::kPanPosition);
  EXPECT_EQ(c.value, 5);
  c = parse_command_token("Pr");
  EXPECT_EQ(c.op, Op::kPanResolution);
  EXPECT_FALSE(c.value.has_value());
  c = parse_command_token("pp-2147483648");
  EXPECT_EQ(c.status, TokenStatus::kOk);
  EXPECT_EQ(c.value, std::numeric_limits<std::int32_t>::min());
  c = parse_command_token("_1");
  EXPECT_EQ(c.op, Op::kSelectUnit);
  EXPECT_EQ(c.value, 1);
  c = parse_command_token("@(38400,0,F)");
  EXPECT_EQ(c.status, TokenStatus::kOk);
  EXPECT_EQ(c.op, Op::kHostBaud);
}

TEST(PtuDeviceCodec, BadTokens) {
  EXPECT_EQ(parse_command_token("XX").status, TokenStatus::kUnknownCommand);
  EXPECT_EQ(parse_command_token("PXU").status, TokenStatus::kUnknownCommand);  // E-series only
  EXPECT_EQ(parse_command_token("?").status, TokenStatus::kUnknownCommand);
  EXPECT_EQ(parse_command_token("").status, TokenStatus::kUnknownCommand);
  EXPECT_EQ(parse_command_token("PR5").status, TokenStatus::kBadArgument);  // query only
  EXPECT_EQ(parse_command_token("A1").status, TokenStatus::kBadArgument);   // action
  EXPECT_EQ(parse_command_token("_").status, TokenStatus::kBadArgument);
  EXPECT_EQ(parse_command_token("pp2147483648").status, TokenStatus::kBadArgument);
  EXPECT_EQ(parse_command_token("pp99999999999999999999").status, TokenStatus::kBadArgument);
  EXPECT_EQ(parse_command_token("pp1a").status, TokenStatus::kBadArgument);
  EXPECT_EQ(parse_command_token("pp-").status, TokenStatus::kBadArgument);
  EXPECT_EQ(parse_command_token("pp--5").status, TokenStatus::kBadArgument);
  EXPECT_EQ(parse_command_token("@38400").status, TokenStatus::kBadArgument);
}

TEST(PtuDeviceCodec, AnyWhitespaceDelimitsManyCommandsPerLine) {
  const auto cmds = tokenize("PP1000 TP-200 \r\nft\n  ed\r\rI\tCI ");
  ASSERT_EQ(cmds.size(), 6U);
  EXPECT_EQ(cmds[0].op, Op::kPanPosition);
  EXPECT_EQ(cmds[1].value, -200);
  EXPECT_EQ(cmds[2].op, Op::kTerse);
  EXPECT_EQ(cmds[3].op, Op::kEchoDisable);
  EXPECT_EQ(cmds[4].op, Op::kImmediate);
  EXPECT_EQ(cmds[5].op, Op::kControlIndependent);
  EXPECT_TRUE(tokenize("pp").empty());  // no delimiter yet
}

TEST(PtuDeviceCodec, OverlongTokenIsUnknownAndTheNextOneParses) {
  const auto cmds = tokenize(std::string(100, 'p') + " pp ");
  ASSERT_EQ(cmds.size(), 2U);
  EXPECT_EQ(cmds[0].status, TokenStatus::kUnknownCommand);
  EXPECT_EQ(cmds[1].status, TokenStatus::kOk);
  EXPECT_EQ(cmds[1].op, Op::kPanPosition);
}

TEST(PtuDeviceCodec, TerseAndVerboseRepliesOfB5) {
  std::string s;
  format_ok(s);
  EXPECT_EQ(s, "*\r\n");
  const auto verbose = [](Op op, std::int64_t v) {
    std::string out;
    format_value(out, Feedback::kVerbose, op, v);
    return out;
  };
  const auto terse = [](Op op, std::int64_t v) {
    std::string out;
    format_value(out, Feedback::kTerse, op, v);
    return out;
  };
  EXPECT_EQ(terse(Op::kPanPosition, 100), "* 100\r\n");
  EXPECT_EQ(terse(Op::kTiltMin, -907), "* -907\r\n");
  EXPECT_EQ(verbose(Op::kPanPosition, -500), "* Current Pan position is -500\r\n");
  EXPECT_EQ(verbose(Op::kPanMin, -3090), "* Minimum Pan position is -3090\r\n");
  EXPECT_EQ(verbose(Op::kPanMax, 3090), "* Maximum Pan position is 3090\r\n");
  EXPECT_EQ(verbose(Op::kTiltMin, -907), "* Minimum Tilt position is -907\r\n");
  EXPECT_EQ(verbose(Op::kTiltMax, 604), "* Maximum Tilt position is 604\r\n");
  EXPECT_EQ(verbose(Op::kPanBaseSpeed, 1000), "* Current Pan base speed is 1000 positions/sec\r\n");
  EXPECT_EQ(verbose(Op::kPanUpperSpeed, 2902), "* Maximum Pan speed is 2902 positions/sec\r\n");
  EXPECT_EQ(verbose(Op::kPanLowerSpeed, 31), "* Minimum Pan speed is 31 positions/sec\r\n");
  EXPECT_EQ(verbose(Op::kPanAccel, 2000), "* Pan acceleration is 2000 positions/sec^2\r\n");
  EXPECT_EQ(verbose(Op::kPanDeltaSpeed, 450), "* Current Pan speed is 450 positions/sec\r\n");

  s.clear();
  format_resolution(s, Feedback::kVerbose, Axis::kPan, 185.1428);
  EXPECT_EQ(s, "* 185.1428 seconds arc per Pan position\r\n");
  s.clear();
  format_resolution(s, Feedback::kTerse, Axis::kTilt, 185.1428);
  EXPECT_EQ(s, "* 185.1428\r\n");
  s.clear();
  format_text(s, kD46VersionText);
  EXPECT_EQ(s,
            "* Pan-Tilt Controller v2.12.1d1(C14/E), (C)2003 Directed Perception, Inc., All "
            "Rights Reserved\r\n");
}

TEST(PtuDeviceCodec, ErrorWordingOfB5) {
  EXPECT_EQ(position_limit_message(Axis::kPan, true, 3090),
            "Maximum allowable Pan position is 3090");
  EXPECT_EQ(position_limit_message(Axis::kTilt, false, -907),
            "Minimum allowable Tilt position is -907");
  EXPECT_EQ(speed_exceeds_message(Axis::kPan, 2902), "Pan speed cannot exceed 2902 positions/sec");
  EXPECT_EQ(speed_below_message(31), "Motor speed cannot be less than 31 pos/sec");
  std::string s;
  format_error(s, position_limit_message(Axis::kPan, true, 3090));
  EXPECT_EQ(s, "! Maximum allowable Pan position is 3090\r\n");
}

// What one side formats, the other side reads back as the same number, in both modes.
TEST(PtuDeviceCodec, FormatterAndHostParserAgree) {
  const Op queries[] = {Op::kPanPosition, Op::kTiltOffset,   Op::kPanMin,        Op::kTiltMax,
                        Op::kPanSpeed,    Op::kTiltUpperSpeed, Op::kPanLowerSpeed, Op::kTiltAccel,
                        Op::kPanBaseSpeed, Op::kTiltDeltaSpeed};
  for (const Feedback fb : {Feedback::kTerse, Feedback::kVerbose}) {
    for (const Op op : queries) {
      std::string bytes;
      format_value(bytes, fb, op, -1234);
      ReplyParser p;
      const auto rs = p.feed(bytes);
      ASSERT_EQ(rs.size(), 1U) << bytes;
      EXPECT_EQ(rs[0].value, -1234.0) << bytes;
    }
    std::string bytes;
    format_resolution(bytes, fb, Axis::kPan, 46.2857);
    EXPECT_EQ(ReplyParser{}.feed(bytes).at(0).value, 46.2857);
  }
}

}  // namespace
}  // namespace eyecontact::ptu
