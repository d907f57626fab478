// Host-side reply parser on every example string of docs/protocols.md B3/B5/B7, echo captures, async
// prefixes, banners and garbage (Part C #13), and chunking independence.

#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "eyecontact/devices/ptu/host_codec.hpp"

namespace eyecontact::ptu {
namespace {

std::vector<Reply> parse(std::string_view bytes) {
  ReplyParser p;
  return p.feed(bytes);
}

std::string describe(const Reply& r) {
  std::ostringstream s;
  s << static_cast<int>(r.kind) << '|' << (r.value ? std::to_string(*r.value) : "-") << '|'
    << r.text << '|' << static_cast<int>(r.error) << '|' << r.axes.pan << r.axes.tilt;
  return s.str();
}

std::vector<std::string> describe_all(const std::vector<Reply>& rs) {
  std::vector<std::string> out;
  for (const auto& r : rs) out.push_back(describe(r));
  return out;
}

void expect_success(const std::string& line, std::optional<double> value) {
  const auto rs = parse(line + "\r\n");
  ASSERT_EQ(rs.size(), 1U) << line;
  EXPECT_EQ(rs[0].kind, ReplyKind::kSuccess) << line;
  if (value) {
    ASSERT_TRUE(rs[0].value.has_value()) << line;
    EXPECT_DOUBLE_EQ(*rs[0].value, *value) << line;
  } else {
    EXPECT_FALSE(rs[0].value.has_value()) << line;
  }
}

TEST(PtuReplyParser, TerseSuccess) {
  expect_success("*", std::nullopt);
  expect_success("* 100", 100.0);
  expect_success("* -500", -500.0);
  expect_success("* 0", 0.0);
  expect_success("* 185.1428", 185.1428);
}

TEST(PtuReplyParser, VerboseStringsOfB5TakeTheFirstNumber) {
  expect_success("* Current Pan position is -500", -500.0);
  expect_success("* Current pan position is 0", 0.0);  // D46-26 lower-case variant
  expect_success("* 185.1428 seconds arc per Pan position", 185.1428);
  expect_success("* 92.5714 seconds arc per position", 92.5714);  // PTU-D300 manual p. 16 wording
  expect_success("* Minimum Pan position is -3090", -3090.0);
  expect_success("* Maximum Pan position is 3090", 3090.0);
  expect_success("* Minimum Tilt position is -907", -907.0);
  expect_success("* Maximum Tilt position is 604", 604.0);
  expect_success("* Current Pan base speed is 1000 positions/sec", 1000.0);
  expect_success("* Maximum Pan speed is 2902 positions/sec", 2902.0);
  expect_success("* Minimum Pan speed is 31 positions/sec", 31.0);
  expect_success("* Pan acceleration is 2000 positions/sec^2", 2000.0);
  expect_success("* Current Pan speed is 450 positions/sec", 450.0);
  expect_success("* Target Pan position is 120", 120.0);  // E-series PO wording [HM]
  expect_success("* Input 30 VDC @ 86 degF", 30.0);
  expect_success("* Limit bounds are ENABLED (soft limits enabled)", std::nullopt);
  expect_success("* ASCII terse mode", std::nullopt);
  expect_success("* Echoing ON", std::nullopt);
  expect_success("* Independent speed control mode", std::nullopt);
  // The version string has digits only inside words: no number, but the text is kept whole.
  const std::string v =
      "Pan-Tilt Controller v2.12.1d1(C14/E), (C)2003 Directed Perception, Inc., All Rights "
      "Reserved";
  const auto rs = parse("* " + v + "\r\n");
  ASSERT_EQ(rs.size(), 1U);
  EXPECT_FALSE(rs[0].value.has_value());
  EXPECT_EQ(rs[0].text, v);
}

TEST(PtuReplyParser, FailuresCarryTheMessageAndAreCountedByKind) {
  ReplyParser p;
  const auto rs = p.feed(
      "! Maximum allowable Pan position is 3090\r\n"
      "! Pan speed cannot exceed 2902 positions/sec\r\n"
      "! Motor speed cannot be less than 31 pos/sec\r\n"
      "! Axis Error\r\n"
      "! Illegal command\r\n");
  ASSERT_EQ(rs.size(), 5U);
  for (const auto& r : rs) EXPECT_EQ(r.kind, ReplyKind::kFailure);
  EXPECT_EQ(rs[0].text, "Maximum allowable Pan position is 3090");
  EXPECT_EQ(rs[0].error, DeviceError::kPositionLimit);
  EXPECT_EQ(rs[1].error, DeviceError::kSpeedLimit);
  EXPECT_EQ(rs[2].error, DeviceError::kSpeedLimit);
  EXPECT_EQ(rs[3].error, DeviceError::kOther);
  EXPECT_EQ(rs[4].error, DeviceError::kIllegalCommand);
  const auto& c = p.counters();
  EXPECT_EQ(c.failures, 5U);
  EXPECT_EQ(c.successes, 0U);
  EXPECT_EQ(c.failures_by_kind[static_cast<std::size_t>(DeviceError::kPositionLimit)], 1U);
  EXPECT_EQ(c.failures_by_kind[static_cast<std::size_t>(DeviceError::kSpeedLimit)], 2U);
  EXPECT_EQ(c.failures_by_kind[static_cast<std::size_t>(DeviceError::kOther)], 1U);
}

TEST(PtuReplyParser, AsyncLimitHitPrefixesTheNextReply) {
  ReplyParser p;
  const auto rs = p.feed("!P* 100\r\n");
  ASSERT_EQ(rs.size(), 2U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kLimitHit);
  EXPECT_EQ(rs[0].axes, (AxisSet{true, false}));
  EXPECT_EQ(rs[1].kind, ReplyKind::kSuccess);
  EXPECT_EQ(rs[1].value, 100.0);

  const auto rt = p.feed("!T*\r\n");  // DP47 treats `!x*` as success
  ASSERT_EQ(rt.size(), 2U);
  EXPECT_EQ(rt[0].axes, (AxisSet{false, true}));
  EXPECT_EQ(rt[1].kind, ReplyKind::kSuccess);

  const auto re = p.feed("!T! Maximum allowable Tilt position is 604\r\n");
  ASSERT_EQ(re.size(), 2U);
  EXPECT_EQ(re[0].kind, ReplyKind::kLimitHit);
  EXPECT_EQ(re[1].kind, ReplyKind::kFailure);
  EXPECT_EQ(re[1].text, "Maximum allowable Tilt position is 604");
  EXPECT_EQ(p.counters().limit_hits_pan, 1U);
  EXPECT_EQ(p.counters().limit_hits_tilt, 2U);
}

TEST(PtuReplyParser, LoneLimitHitIsReportedAtOnceOrOnFlush) {
  ReplyParser p;
  // `!P!T` cannot grow into a reset reply: reported without waiting for more bytes.
  EXPECT_EQ(p.feed("!P!T").size(), 2U);
  // `!T` might still become `!T!T!P!P*`: held until the next byte or a flush.
  EXPECT_TRUE(p.feed("!T").empty());
  std::vector<Reply> out;
  p.flush_pending(out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].kind, ReplyKind::kLimitHit);
  EXPECT_TRUE(out[0].axes.tilt);
  // A line end also releases it.
  const auto rs = p.feed("!P\r\n");
  ASSERT_EQ(rs.size(), 1U);
  EXPECT_TRUE(rs[0].axes.pan);
}

TEST(PtuReplyParser, ResetCompletion) {
  for (const std::string bytes : {"!T!T!P!P*", "!T!T!P!P*\r\n"}) {
    ReplyParser p;
    const auto rs = p.feed(bytes);
    ASSERT_EQ(rs.size(), 1U) << bytes;
    EXPECT_EQ(rs[0].kind, ReplyKind::kResetComplete);
    EXPECT_EQ(rs[0].axes, (AxisSet{true, true}));
    EXPECT_EQ(p.counters().resets, 1U);
    EXPECT_EQ(p.counters().limit_hits_pan + p.counters().limit_hits_tilt, 0U);
  }
  // No line end after the reset: the next reply must still parse (CB reads exactly 9 bytes).
  const auto rs = parse("!T!T!P!P** 5\r\n");
  ASSERT_EQ(rs.size(), 2U);
  EXPECT_EQ(rs[1].kind, ReplyKind::kSuccess);
  EXPECT_EQ(rs[1].value, 5.0);
  // FLIR v3 single-axis forms (B7, the INDI driver).
  const auto rp = parse("!P!P*\r\n");
  ASSERT_EQ(rp.size(), 1U);
  EXPECT_EQ(rp[0].axes, (AxisSet{true, false}));
  const auto rtt = parse("!T!T*\r\n");
  ASSERT_EQ(rtt.size(), 1U);
  EXPECT_EQ(rtt[0].kind, ReplyKind::kResetComplete);
  EXPECT_EQ(rtt[0].axes, (AxisSet{false, true}));
}

TEST(PtuReplyParser, EchoOnCapturesOfIndi) {
  {
    ReplyParser p;
    const auto rs = p.feed("PP\r\n* 100\r\n");
    ASSERT_EQ(rs.size(), 1U);
    EXPECT_EQ(rs[0].value, 100.0);
    EXPECT_EQ(p.counters().echo_lines, 1U);
  }
  {
    ReplyParser p;
    const auto rs = p.feed("PP * 100\r\nTP\r\n* 600\r\n");
    ASSERT_EQ(rs.size(), 2U);
    EXPECT_EQ(rs[0].value, 100.0);
    EXPECT_EQ(rs[1].value, 600.0);
    EXPECT_EQ(p.counters().garbage_lines, 0U);
  }
  {
    ReplyParser p;
    const auto rs = p.feed("ED *\r\n*\r\n*\r\n*\r\n");
    ASSERT_EQ(rs.size(), 4U);
    for (const auto& r : rs) EXPECT_EQ(r.kind, ReplyKind::kSuccess);
  }
  // Our own lower-case commands echoed, with values, several on one line.
  const auto rs = parse("pp1500 tp-20 *\r\n");
  ASSERT_EQ(rs.size(), 1U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kSuccess);
  // A reset asked for with echo on: the echo precedes the reset reply.
  const auto rr = parse("r !T!T!P!P*\r\n");
  ASSERT_EQ(rr.size(), 1U);
  EXPECT_EQ(rr[0].kind, ReplyKind::kResetComplete);
}

TEST(PtuReplyParser, BannerAndUnsolicitedTextAreNotReplies) {
  ReplyParser p;
  const auto rs = p.feed(
      "\r\n\r\n### PAN-TILT CONTROLLER\r\n"
      "FLIR Pan-Tilt Unit v3.3.0, (C)2011 FLIR Motion Control Systems\r\n"
      "Initializing...*\r\n"
      "independent (default) speed control mode\r\n"
      "* 42\r\n");
  ASSERT_EQ(rs.size(), 5U);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rs[i].kind, ReplyKind::kUnsolicited) << i;
  EXPECT_EQ(rs[0].text, "### PAN-TILT CONTROLLER");
  EXPECT_EQ(rs[2].text, "Initializing...*");
  EXPECT_EQ(rs[4].kind, ReplyKind::kSuccess);
  EXPECT_EQ(rs[4].value, 42.0);
  EXPECT_EQ(p.counters().garbage_lines, 4U);
  EXPECT_EQ(p.counters().successes, 1U);
}

TEST(PtuReplyParser, LineEndings) {
  const auto crlf = parse("* 1\r\n* 2\r\n");
  const auto lf = parse("* 1\n* 2\n");
  const auto cr = parse("* 1\r* 2\r");
  ASSERT_EQ(crlf.size(), 2U);
  EXPECT_EQ(describe_all(crlf), describe_all(lf));
  EXPECT_EQ(describe_all(crlf), describe_all(cr));
  EXPECT_TRUE(parse("* 3").empty());  // no line end yet: not a reply yet
}

TEST(PtuReplyParser, OverlongLineIsDiscardedAndParsingResyncs) {
  ReplyParser p;
  std::string junk(3 * ReplyParser::kMaxLineBytes, 'x');
  junk[100] = '*';
  const auto rs = p.feed(junk + "\r\n* 7\r\n");
  ASSERT_EQ(rs.size(), 1U);
  EXPECT_EQ(rs[0].value, 7.0);
  EXPECT_EQ(p.counters().overlong_lines, 1U);
  EXPECT_EQ(p.counters().garbage_lines, 1U);
}

TEST(PtuReplyParser, BinaryJunkIsGarbage) {
  ReplyParser p;
  using namespace std::string_literals;
  const std::string junk = "\x00\xff* 3\r\n\x07\x1b[2J\r\n* 4\r\n"s;
  ASSERT_EQ(junk.size(), 19U);
  const auto rs = p.feed(junk);
  ASSERT_EQ(rs.size(), 3U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kUnsolicited);
  EXPECT_EQ(rs[1].kind, ReplyKind::kUnsolicited);
  EXPECT_EQ(rs[2].value, 4.0);
  EXPECT_EQ(p.counters().garbage_lines, 2U);
}

TEST(PtuReplyParser, ResetForgetsAPartialLine) {
  ReplyParser p;
  EXPECT_TRUE(p.feed("* 12").empty());
  p.reset();
  const auto rs = p.feed("34\r\n* 5\r\n");
  ASSERT_EQ(rs.size(), 2U);
  EXPECT_EQ(rs[0].kind, ReplyKind::kUnsolicited);  // "34" alone is no reply
  EXPECT_EQ(rs[1].value, 5.0);
}

TEST(PtuReplyParser, ChunkingDoesNotChangeTheEvents) {
  const std::string stream =
      "\r\n### PAN-TILT CONTROLLER\r\nInitializing...*\r\nft *\r\ned *\r\n* 185.1428\r\n"
      "!P* 100\r\n!T!T!P!P*\r\n* Current Pan position is -500\r\nPP\r\n* 100\r\n"
      "! Maximum allowable Pan position is 3090\r\n!T!P* 3\r\n" +
      std::string(400, 'y') + "\r\n* 9\r* 10\n!P!P*\r\nED *\r\n*\r\n";
  ReplyParser whole;
  const auto expected = describe_all(whole.feed(stream));
  ASSERT_GT(expected.size(), 10U);

  ReplyParser bytewise;
  std::vector<Reply> got;
  for (const char c : stream) bytewise.feed(std::string_view(&c, 1), got);
  EXPECT_EQ(describe_all(got), expected);
  EXPECT_EQ(bytewise.counters().garbage_lines, whole.counters().garbage_lines);
  EXPECT_EQ(bytewise.counters().resets, whole.counters().resets);

  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    ReplyParser chunked;
    std::vector<Reply> out;
    std::size_t i = 0;
    while (i < stream.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 17, stream.size() - i);
      chunked.feed(std::string_view(stream).substr(i, n), out);
      i += n;
    }
    EXPECT_EQ(describe_all(out), expected) << "trial " << trial;
  }
}

}  // namespace
}  // namespace eyecontact::ptu
