#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "eyecontact/core/fixed_format.hpp"
#include "eyecontact/core/random.hpp"
#include "eyecontact/core/record.hpp"

namespace eyecontact {
namespace {

nlohmann::json parse(Record& r) {
  std::string_view line = r.line();
  EXPECT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  return nlohmann::json::parse(line);
}

TEST(Record, BuildsOneJsonObjectPerLine) {
  Record r(12.3456789, "state");
  r.field("from", "IDLE").field("to", "OBSERVE").field("n", 3).field("ok", true);
  const auto j = parse(r);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 12.345679);
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["from"], "IDLE");
  EXPECT_EQ(j["to"], "OBSERVE");
  EXPECT_EQ(j["n"], 3);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(r.type(), "state");
  EXPECT_FALSE(r.overflowed());
}

TEST(Record, EscapesStringsAndNullsNonFiniteNumbers) {
  Record r(0.0, "x");
  r.field("text", std::string_view("say \"hi\"\n\\ \x01"))
      .field("nan", std::nan(""))
      .field("inf", INFINITY)
      .null_field("none");
  const auto j = parse(r);
  EXPECT_EQ(j["text"], "say \"hi\"\n\\ \x01");
  EXPECT_TRUE(j["nan"].is_null());
  EXPECT_TRUE(j["inf"].is_null());
  EXPECT_TRUE(j["none"].is_null());
}

TEST(Record, ArraysAndObjectsNest) {
  Record r(1.0, "episode");
  r.begin_array("actions").element("HT").element("HS").element("RT").end_array();
  r.begin_object("head").field("x", 1.5).begin_array("v").element(1.0).element(-2.25).end_array()
      .end_object();
  r.begin_array("empty").end_array();
  r.field("after", 1);
  const auto j = parse(r);
  EXPECT_EQ(j["actions"], nlohmann::json::array({"HT", "HS", "RT"}));
  EXPECT_DOUBLE_EQ(j["head"]["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["head"]["v"][1].get<double>(), -2.25);
  EXPECT_TRUE(j["empty"].empty());
  EXPECT_EQ(j["after"], 1);
}

TEST(Record, NumbersAreCompactAndNegativeZeroIsZero) {
  Record r(2.0, "n");
  r.field("a", 2.0).field("b", -0.00001).field("c", 1.25, 2);
  const std::string line(r.line());
  EXPECT_NE(line.find("\"t\":2,"), std::string::npos) << line;
  EXPECT_NE(line.find("\"a\":2,"), std::string::npos) << line;
  EXPECT_NE(line.find("\"b\":0,"), std::string::npos) << line;
  EXPECT_NE(line.find("\"c\":1.25}"), std::string::npos) << line;
}

// Numbers take an integer path when their rounding is unambiguous, fmt's otherwise: every value
// reads exactly as fmt's "{:.Nf}" with the trailing zeros trimmed (the one format of the logs).
TEST(Record, NumbersReadAsFmtWritesThem) {
  auto reference = [](double v, int decimals) {
    std::string s = fmt::format("{:.{}f}", v, decimals);
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    return s == "-0" ? std::string("0") : s;
  };
  auto written = [](double v, int decimals) {
    Record r(0.0, "n");
    r.field("v", v, decimals);
    std::string line(r.line());
    const auto at = line.find("\"v\":") + 4;
    return line.substr(at, line.size() - at - 2);  // up to "}\n"
  };
  Xoshiro256 next(5);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const int decimals = static_cast<int>(next() % 8);
    const double magnitude = std::pow(10.0, static_cast<double>(next() % 14) - 6.0);
    double v = (static_cast<double>(next() >> 11) / 9007199254740992.0 - 0.5) * magnitude;
    if (i % 7 == 0) v = std::round(v * 1000.0) / 1000.0;  // short decimals, ties (x.xxx5) too
    if (i % 11 == 0) v = (static_cast<double>(next() % 2001) - 1000.0) / 1000.0 + 0.0005;
    ASSERT_EQ(written(v, decimals), reference(v, decimals)) << fmt::format("{:.17g}", v);
    ++checked;
  }
  for (double v : {0.0, -0.0, 0.5, -0.5, 1.5, 2.5, 0.0005, -0.0005, 1e12, -1e12, 123456.789})
    for (int d = 0; d <= 9; ++d) EXPECT_EQ(written(v, d), reference(v, d)) << v << " " << d;
  EXPECT_EQ(checked, 200000);
}

// The head datagram's numbers: format_fixed untrimmed is fmt's "{:.Nf}" itself, the sign of a
// negative that rounds to zero and non-finite values included.
TEST(FixedFormat, UntrimmedIsFmtsFixedNotation) {
  Xoshiro256 next(9);
  char out[64];
  for (int i = 0; i < 200000; ++i) {
    const int decimals = static_cast<int>(next() % 10);
    const double magnitude = std::pow(10.0, static_cast<double>(next() % 16) - 7.0);
    double v = (static_cast<double>(next() >> 11) / 9007199254740992.0 - 0.5) * magnitude;
    if (i % 5 == 0) v = std::round(v * 10000.0) / 10000.0 + (i % 10 == 0 ? 0.00005 : 0.0);
    const std::string expected = fmt::format("{:.{}f}", v, decimals);
    ASSERT_EQ(std::string(out, format_fixed(v, decimals, out, sizeof out, false)), expected)
        << fmt::format("{:.17g}", v) << " with " << decimals;
  }
  for (double v : {-0.0, -0.00001, 0.00001, std::nan(""), HUGE_VAL, -HUGE_VAL, 1e300, -123.45675})
    for (int d = 0; d <= 9; ++d) {
      std::string appended = "x";
      append_fixed(appended, v, d, false);
      EXPECT_EQ(appended, "x" + fmt::format("{:.{}f}", v, d));
      if (std::fabs(v) < 1e20) {
        EXPECT_EQ(std::string(out, format_fixed(v, d, out, sizeof out, false)), appended.substr(1));
      }
    }
  // A text longer than the buffer is cut at its end.
  EXPECT_EQ(format_fixed(1e300, 2, out, sizeof out, false), sizeof out);
}

TEST(Record, OverflowIsFlaggedNotTruncatedSilently) {
  Record r(0.0, "big");
  const std::string chunk(100, 'a');
  for (int i = 0; i < 40; ++i) r.field("k", chunk);
  EXPECT_TRUE(r.overflowed());
  EXPECT_LE(r.line().size(), Record::kCapacity);
}

}  // namespace
}  // namespace eyecontact
