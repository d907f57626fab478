// Requests: host-side encoding and sensor-side framing/parsing (docs/protocols.md A2, A3, A5).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "eyecontact/devices/scip/request.hpp"

namespace eyecontact::scip {
namespace {

std::string status_of(std::string_view line) {
  return std::string(parse_request(line).status.text());
}

TEST(ScipRequestEncode, ScanCommands) {
  EXPECT_EQ(encode_request(Request::md({384, 386, 1, 0, 1})), "MD0384038601001\n");  // A9
  EXPECT_EQ(encode_request(Request::md({44, 725, 1, 0, 0})), "MD0044072501000\n");   // A7
  EXPECT_EQ(encode_request(Request::ms({0, 768, 3, 9, 99}, "id.1")), "MS0000076803999;id.1\n");
  EXPECT_EQ(encode_request(Request::gd({44, 725, 1})), "GD0044072501\n");
  EXPECT_EQ(encode_request(Request::gs({10, 20, 0})), "GS0010002000\n");
}

TEST(ScipRequestEncode, OtherCommands) {
  EXPECT_EQ(encode_request(Request::simple(Command::kQT)), "QT\n");
  EXPECT_EQ(encode_request(Request::simple(Command::kBM, "a b")), "BM;a b\n");
  EXPECT_EQ(encode_request(Request::simple(Command::kRS)), "RS\n");
  EXPECT_EQ(encode_request(Request::simple(Command::kPP)), "PP\n");
  EXPECT_EQ(encode_request(Request::simple(Command::kVV)), "VV\n");
  EXPECT_EQ(encode_request(Request::simple(Command::kII)), "II\n");
  EXPECT_EQ(encode_request(Request::simple(Command::kScip20)), "SCIP2.0\n");
  EXPECT_EQ(encode_request(Request::tm(0)), "TM0\n");
  EXPECT_EQ(encode_request(Request::tm(1)), "TM1\n");
  EXPECT_EQ(encode_request(Request::tm(2)), "TM2\n");
  EXPECT_EQ(encode_request(Request::ss(115200)), "SS115200\n");
  EXPECT_EQ(encode_request(Request::ss(19200)), "SS019200\n");
  EXPECT_EQ(encode_request(Request::cr(5)), "CR05\n");
  EXPECT_EQ(encode_request(Request::hs(1)), "HS1\n");
}

TEST(ScipRequestEncode, ProgrammerErrorsThrow) {
  EXPECT_THROW(encode_request(Request::md({10000, 0, 1, 0, 0})), std::invalid_argument);
  EXPECT_THROW(encode_request(Request::md({0, 10, 100, 0, 0})), std::invalid_argument);
  EXPECT_THROW(encode_request(Request::simple(Command::kQT, "this tag is far too long")),
               std::invalid_argument);
  EXPECT_THROW(encode_request(Request::simple(Command::kQT, "semi;colon")), std::invalid_argument);
  EXPECT_THROW(encode_request(Request{}), std::invalid_argument);
}

TEST(ScipRequestParse, RoundTripsEveryEncodedRequest) {
  const std::vector<Request> requests = {
      Request::md({44, 725, 1, 0, 0}), Request::ms({0, 768, 99, 9, 99}, "x@y+z_1"),
      Request::gd({100, 200, 2}), Request::gs({0, 0, 0}), Request::tm(1), Request::ss(750000),
      Request::cr(99), Request::hs(0), Request::simple(Command::kII, "tag"),
      Request::simple(Command::kScip20)};
  for (const Request& r : requests) {
    std::string line = encode_request(r);
    line.pop_back();  // the terminator
    const ParsedRequest p = parse_request(line);
    ASSERT_TRUE(p.ok()) << line << " -> " << p.status.text();
    EXPECT_EQ(p.request.command, r.command) << line;
    EXPECT_EQ(p.request.scan.start, r.scan.start) << line;
    EXPECT_EQ(p.request.scan.end, r.scan.end) << line;
    EXPECT_EQ(p.request.tag, r.tag) << line;
    EXPECT_EQ(encode_request(p.request), line + "\n");
  }
}

TEST(ScipRequestParse, ParameterErrorsOfA3) {
  EXPECT_EQ(status_of("MD0044072501000"), "00");
  EXPECT_EQ(status_of("MDx044072501000"), "01");  // start non-numeric
  EXPECT_EQ(status_of("MD00440x2501000"), "02");  // end non-numeric
  EXPECT_EQ(status_of("MD004407250x000"), "03");  // cluster non-numeric
  EXPECT_EQ(status_of("MD0044076901000"), "04");  // end 769 > 768
  EXPECT_EQ(status_of("MD0725004401000"), "05");  // end < start
  EXPECT_EQ(status_of("MD00440725010x0"), "07");  // count non-numeric
  EXPECT_EQ(status_of("MD004407250100x"), "07");
  EXPECT_EQ(status_of("MD00440725010x00"), "0D");  // one char too many
  EXPECT_EQ(status_of("MD0044072501x00"), "06");  // interval non-numeric
  EXPECT_EQ(status_of("MD00440725010"), "0C");    // too short
  EXPECT_EQ(status_of("GD0044072501"), "00");
  EXPECT_EQ(status_of("GD004407250"), "0C");
  EXPECT_EQ(status_of("GD0044077001"), "04");
  EXPECT_EQ(status_of("TM3"), "01");
  EXPECT_EQ(status_of("TM"), "0C");
  EXPECT_EQ(status_of("HS2"), "01");
  EXPECT_EQ(status_of("SS12345x"), "01");
  EXPECT_EQ(status_of("SS123456"), "02");  // not a supported bit rate
  EXPECT_EQ(status_of("CR11"), "02");
  EXPECT_EQ(status_of("CRab"), "01");
  EXPECT_EQ(status_of("QTX"), "0D");
  EXPECT_EQ(status_of("XX"), "0E");
  EXPECT_EQ(status_of("Q"), "0E");
  EXPECT_EQ(status_of("qt"), "0E");  // SCIP symbols are upper case
}

TEST(ScipRequestParse, TagRules) {
  const ParsedRequest ok = parse_request("QT;Abc 1.2_3+4@5");
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.request.tag, "Abc 1.2_3+4@5");
  EXPECT_EQ(status_of("QT;0123456789abcdef"), "00");   // 16 chars: allowed
  EXPECT_EQ(status_of("QT;0123456789abcdefg"), "0G");  // 17 chars
  EXPECT_EQ(status_of("QT;a-b"), "0H");
  EXPECT_EQ(status_of("QT;a;b"), "0H");
  EXPECT_EQ(status_of("MD0044072501000;t"), "00");
  EXPECT_EQ(status_of("MD0044072501000;"), "00");  // empty tag is harmless
}

TEST(ScipScanEcho, ParsesBlockEchoes) {
  const auto e = parse_scan_echo("MD0384038601000;tag");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->command, Command::kMD);
  EXPECT_EQ(e->params, (ScanParams{384, 386, 1, 0, 0}));
  EXPECT_EQ(e->tag, "tag");
  EXPECT_FALSE(parse_scan_echo("MD03840386010"));
  EXPECT_FALSE(parse_scan_echo("QT"));
  EXPECT_EQ(scan_value_count({44, 725, 1, 0, 0}), 682);
  EXPECT_EQ(scan_value_count({44, 725, 0, 0, 0}), 682);  // cluster 00 behaves as 1
  EXPECT_EQ(scan_value_count({44, 725, 3, 0, 0}), 228);  // ceil(682/3)
  EXPECT_EQ(scan_value_count({0, 0, 99, 0, 0}), 1);
}

TEST(ScipRequestFramer, AcceptsLfCrAndCrLfAndIgnoresEmptyLines) {
  RequestFramer f;
  std::vector<std::string> lines;
  const std::string in = "QT\nBM\rVV\r\n\n\r\nPP;x\n";
  f.feed(std::span<const char>(in), [&](std::string_view l) { lines.emplace_back(l); });
  EXPECT_EQ(lines, (std::vector<std::string>{"QT", "BM", "VV", "PP;x"}));
}

TEST(ScipRequestFramer, ByteByByteEqualsWhole) {
  const std::string in = "MD0044072501000\r\nQT\rII\n";
  RequestFramer whole;
  RequestFramer bytes;
  std::vector<std::string> a;
  std::vector<std::string> b;
  whole.feed(std::span<const char>(in), [&](std::string_view l) { a.emplace_back(l); });
  for (char c : in) {
    bytes.feed(std::span<const char>(&c, 1), [&](std::string_view l) { b.emplace_back(l); });
  }
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a, b);
}

TEST(ScipRequestFramer, DropsOverlongLineAndRecovers) {
  RequestFramer f;
  std::vector<std::string> lines;
  const std::string in = std::string(200, 'A') + "\nQT\n";
  f.feed(std::span<const char>(in), [&](std::string_view l) { lines.emplace_back(l); });
  EXPECT_EQ(f.overlong_lines(), 1u);
  EXPECT_EQ(lines, (std::vector<std::string>{"QT"}));
}

}  // namespace
}  // namespace eyecontact::scip
