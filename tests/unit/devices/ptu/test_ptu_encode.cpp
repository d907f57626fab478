// Host-side command encoding: exact bytes (docs/protocols.md B2: lower case, one trailing space).

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "eyecontact/devices/ptu/device_codec.hpp"
#include "eyecontact/devices/ptu/host_codec.hpp"

namespace eyecontact::ptu {
namespace {

TEST(PtuEncode, QueriesAndActionsAreLowerCaseWithOneSpace) {
  const std::vector<std::pair<Op, std::string>> cases{
      {Op::kPanPosition, "pp "},        {Op::kTiltPosition, "tp "},
      {Op::kPanOffset, "po "},          {Op::kTiltOffset, "to "},
      {Op::kPanResolution, "pr "},      {Op::kTiltResolution, "tr "},
      {Op::kPanMin, "pn "},             {Op::kPanMax, "px "},
      {Op::kTiltMin, "tn "},            {Op::kTiltMax, "tx "},
      {Op::kPanSpeed, "ps "},           {Op::kTiltSpeed, "ts "},
      {Op::kPanUpperSpeed, "pu "},      {Op::kPanLowerSpeed, "pl "},
      {Op::kTiltUpperSpeed, "tu "},     {Op::kTiltLowerSpeed, "tl "},
      {Op::kPanAccel, "pa "},           {Op::kTiltAccel, "ta "},
      {Op::kPanBaseSpeed, "pb "},       {Op::kTiltBaseSpeed, "tb "},
      {Op::kPanDeltaSpeed, "pd "},      {Op::kTiltDeltaSpeed, "td "},
      {Op::kLimitQuery, "l "},          {Op::kLimitEnable, "le "},
      {Op::kLimitDisable, "ld "},       {Op::kControlIndependent, "ci "},
      {Op::kControlVelocity, "cv "},    {Op::kImmediate, "i "},
      {Op::kSlaved, "s "},              {Op::kAwait, "a "},
      {Op::kHalt, "h "},                {Op::kHaltPan, "hp "},
      {Op::kHaltTilt, "ht "},           {Op::kReset, "r "},
      {Op::kEchoEnable, "ee "},         {Op::kEchoDisable, "ed "},
      {Op::kTerse, "ft "},              {Op::kVerbose, "fv "},
      {Op::kVersion, "v "},             {Op::kSaveDefaults, "ds "},
      {Op::kRestoreDefaults, "dr "},    {Op::kFactoryDefaults, "df "},
  };
  for (const auto& [op, bytes] : cases) {
    EXPECT_EQ(encode_command(op), bytes) << mnemonic(op);
  }
}

TEST(PtuEncode, SetsCarrySignedDecimalValues) {
  EXPECT_EQ(encode_command(Op::kPanPosition, 1500), "pp1500 ");
  EXPECT_EQ(encode_command(Op::kTiltPosition, -200), "tp-200 ");
  EXPECT_EQ(encode_command(Op::kPanOffset, -1500), "po-1500 ");
  EXPECT_EQ(encode_command(Op::kTiltOffset, 0), "to0 ");
  EXPECT_EQ(encode_command(Op::kPanSpeed, 1000), "ps1000 ");
  EXPECT_EQ(encode_command(Op::kTiltSpeed, -31), "ts-31 ");
  EXPECT_EQ(encode_command(Op::kPanUpperSpeed, 2902), "pu2902 ");
  EXPECT_EQ(encode_command(Op::kTiltLowerSpeed, 31), "tl31 ");
  EXPECT_EQ(encode_command(Op::kPanAccel, 2000), "pa2000 ");
  EXPECT_EQ(encode_command(Op::kTiltBaseSpeed, 1000), "tb1000 ");
  EXPECT_EQ(encode_command(Op::kPanDeltaSpeed, -50), "pd-50 ");
  EXPECT_EQ(encode_command(Op::kSelectUnit, 0), "_0 ");
  EXPECT_EQ(encode_command(Op::kPanPosition, std::numeric_limits<std::int32_t>::min()),
            "pp-2147483648 ");
}

TEST(PtuEncode, AppendsToTheCallersBuffer) {
  std::string out = "x";
  encode_command(out, Op::kTerse);
  encode_command(out, Op::kEchoDisable);
  encode_command(out, Op::kPanPosition, 7);
  EXPECT_EQ(out, "xft ed pp7 ");
}

TEST(PtuEncode, ValueOnOpsThatTakeNoneIsAProgrammerMistake) {
  EXPECT_THROW(encode_command(Op::kPanResolution, 5), std::invalid_argument);
  EXPECT_THROW(encode_command(Op::kAwait, 1), std::invalid_argument);
  EXPECT_THROW(encode_command(Op::kSelectUnit), std::invalid_argument);
  EXPECT_THROW(encode_command(Op::kHostBaud), std::invalid_argument);
}

// The device side reads back exactly what the host side writes (same table, B2).
TEST(PtuEncode, DeviceParserReadsEveryEncodedCommandBack) {
  for (int i = 0; i <= static_cast<int>(Op::kFactoryDefaults); ++i) {
    const auto op = static_cast<Op>(i);
    std::string bytes = encode_command(op);
    if (op_info(op).form == OpForm::kQueryOrSet) bytes += encode_command(op, -42);
    CommandTokenizer tok;
    std::vector<DeviceCommand> cmds;
    for (const char c : bytes) {
      if (auto cmd = tok.push(c)) cmds.push_back(*cmd);
    }
    ASSERT_FALSE(cmds.empty()) << mnemonic(op);
    EXPECT_EQ(cmds[0].status, TokenStatus::kOk) << mnemonic(op);
    EXPECT_EQ(cmds[0].op, op) << mnemonic(op);
    EXPECT_FALSE(cmds[0].value.has_value());
    if (cmds.size() > 1) {
      EXPECT_EQ(cmds[1].op, op);
      EXPECT_EQ(cmds[1].value, -42);
    }
  }
}

}  // namespace
}  // namespace eyecontact::ptu
