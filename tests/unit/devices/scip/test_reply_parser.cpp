// Reply parsing and encoding (docs/protocols.md A2, A6, A7, A9): byte-exact examples, round trips,
// chunked feeding and resynchronisation.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/reply_encoder.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace eyecontact::scip {
namespace {

// A copy of what a Reply shows, to compare replies after the parser moved on.
struct Seen {
  std::string echo;
  std::string status;
  bool status_sum_ok = false;
  std::vector<std::string> lines;
  std::vector<bool> sums;
  friend bool operator==(const Seen&, const Seen&) = default;
};

Seen copy(const Reply& r) {
  Seen s{std::string(r.echo()), std::string(r.status().text()), r.status_sum_ok(), {}, {}};
  for (std::size_t i = 0; i < r.line_count(); ++i) {
    s.lines.emplace_back(r.line(i).payload);
    s.sums.push_back(r.line(i).sum_ok);
  }
  return s;
}

std::vector<Seen> parse_all(ReplyParser& p, std::string_view bytes) {
  std::vector<Seen> out;
  p.feed_all(std::span<const char>(bytes), [&](const Reply& r) { out.push_back(copy(r)); });
  return out;
}

// The A9 session, sensor side, byte exact.
constexpr std::string_view kA9Reply =
    "MD0384038601001\n00P\n\n"
    "MD0384038601000\n99b\n0N90W\n0?X0CB1DhI\n\n";

constexpr std::string_view kA6Vv =
    "VV\n00P\n"
    "VEND:Hokuyo Automatic Co.,Ltd.;[\n"
    "PROD:SOKUIKI Sensor URG-04LX;[\n"
    "FIRM:3.1.00(18/Jan./2007);`\n"
    "PROT:SCIP 2.0;N\n"
    "SERI:H0614967;V\n\n";
constexpr std::string_view kA6Pp =
    "PP\n00P\n"
    "MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\n"
    "DMIN:20;4\n"
    "DMAX:5600;_\n"
    "ARES:1024;\\\n"
    "AMIN:44;7\n"
    "AMAX:725;o\n"
    "AFRT:384;6\n"
    "SCAN:600;e\n\n";
constexpr std::string_view kA6Ii =
    "II\n00P\n"
    "MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\n"
    "LASR:OFF;7\n"
    "SCSP:Initial(600[rpm])<-Default setting by user;A\n"
    "MESM:IDLE;:\n"
    "SBPS:19200[bps]<-Default setting by user;A\n"
    "TIME:081615;N\n"
    "STAT:Sensor works well.;8\n\n";

TEST(ScipReplyEncoder, ReproducesA9SensorBytes) {
  std::string out;
  append_simple_reply(out, "MD0384038601001", kStatusOk);
  const std::uint16_t values[] = {1000, 1234, 5432};
  append_scan_reply(out, scan_block_echo("MD0384038601001", 0), kStatusScanData, 123456, values, 3);
  EXPECT_EQ(out, kA9Reply);
}

TEST(ScipReplyEncoder, ReproducesA6Replies) {
  const UrgIdentity id;
  std::string vv;
  append_vv_reply(vv, "VV", id);
  EXPECT_EQ(vv, kA6Vv);
  std::string pp;
  append_pp_reply(pp, "PP", id);
  EXPECT_EQ(pp, kA6Pp);
  std::string ii;
  UrgStateText st;
  st.time = "081615";
  append_ii_reply(ii, "II", id, st);
  EXPECT_EQ(ii, kA6Ii);
}

TEST(ScipReplyEncoder, StatusLinesAndEchoes) {
  std::string out;
  append_status(out, kStatusOk);
  append_status(out, kStatusScanData);
  append_status(out, kStatusUndefined);
  append_status(out, kStatusSwitched);
  EXPECT_EQ(out, "00P\n99b\n0Ee\n0\n");
  EXPECT_EQ(scan_block_echo("MD0044072501005", 4), "MD0044072501004");
  EXPECT_EQ(scan_block_echo("MD0044072501005;t", 3), "MD0044072501003;t");
  std::string info;
  append_info_line(info, "DMIN", "20");
  EXPECT_EQ(info, "DMIN:20;4\n");
}

TEST(ScipReplyEncoder, FullScanIs2137BytesWithA7LineLayout) {
  std::vector<std::uint16_t> v(682, 1000);
  std::string out;
  append_scan_reply(out, "MD0044072501000", kStatusScanData, 0, v, 3);
  EXPECT_EQ(out.size(), 2137u);  // A1
  // 31 full 64-char lines + one 62-char line (A7).
  ReplyParser p;
  const auto seen = parse_all(p, out);
  ASSERT_EQ(seen.size(), 1u);
  ASSERT_EQ(seen[0].lines.size(), 1u + 32u);
  for (std::size_t i = 1; i <= 31; ++i) EXPECT_EQ(seen[0].lines[i].size(), 64u);
  EXPECT_EQ(seen[0].lines[32].size(), 62u);
}

// append_scan_reply writes a scan's data lines in place; DataLineWriter, a character at a time,
// is the plain statement of A7's layout: both give the same bytes for every count and width.
TEST(ScipReplyEncoder, ScanDataLinesAreWhatTheLineWriterWrites) {
  std::uint32_t state = 7;
  for (int width : {2, 3}) {
    for (std::size_t n : {0u, 1u, 21u, 22u, 64u, 100u, 341u, 682u, 769u}) {
      std::vector<std::uint16_t> v(n);
      for (auto& x : v) x = static_cast<std::uint16_t>((state = state * 1103515245u + 12345u) >> 16);
      std::string fast = "prefix";
      append_scan_reply(fast, "MD0044072501000", kStatusScanData, 4321, v, width);
      std::string plain = "prefix";
      append_echo(plain, "MD0044072501000");
      append_status(plain, kStatusScanData);
      char ts[4];
      encode(4321, 4, ts);
      append_data_line(plain, std::string_view(ts, 4));
      DataLineWriter w(plain);
      char buf[4];
      for (std::uint16_t x : v) {
        encode(x, width, buf);
        w.put(std::string_view(buf, static_cast<std::size_t>(width)));
      }
      w.finish();
      plain += '\n';
      EXPECT_EQ(fast, plain) << "width " << width << ", " << n << " values";
    }
  }
}

TEST(ScipReplyParser, A9SessionDecodes) {
  ReplyParser p;
  std::vector<LaserScan> scans;
  std::vector<DecodeError> errors;
  std::vector<ScanInfo> infos;
  p.feed_all(std::span<const char>(kA9Reply), [&](const Reply& r) {
    LaserScan s;
    ScanInfo info;
    errors.push_back(decode_scan(r, s, &info));
    scans.push_back(s);
    infos.push_back(info);
  });
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], DecodeError::kNotAScan);  // the acknowledgement
  ASSERT_EQ(errors[1], DecodeError::kNone);
  EXPECT_EQ(scans[1].sensor_ms, 123456u);
  EXPECT_EQ(scans[1].first_step, 384);
  EXPECT_EQ(scans[1].count, 3);
  EXPECT_EQ(scans[1].ranges_mm[0], 1000);
  EXPECT_EQ(scans[1].ranges_mm[1], 1234);
  EXPECT_EQ(scans[1].ranges_mm[2], 5432);
  EXPECT_EQ(infos[1].echo.params.count, 0);  // remaining scans
  EXPECT_EQ(remaining_scans("MD0044072501005;x"), 5);
  EXPECT_EQ(remaining_scans("GD0044072501"), std::nullopt);
  EXPECT_EQ(infos[1].value_count, 3);
  EXPECT_EQ(p.stats().replies, 2u);
  EXPECT_EQ(p.stats().errors(), 0u);
}

TEST(ScipReplyParser, A6RepliesDecode) {
  ReplyParser p;
  std::vector<Seen> seen;
  std::optional<VersionInfo> vv;
  std::optional<SensorParams> pp;
  std::optional<SensorState> ii;
  const std::string all = std::string(kA6Vv) + std::string(kA6Pp) + std::string(kA6Ii);
  p.feed_all(std::span<const char>(all), [&](const Reply& r) {
    if (r.command() == Command::kVV) vv = decode_vv(r);
    if (r.command() == Command::kPP) pp = decode_pp(r);
    if (r.command() == Command::kII) ii = decode_ii(r);
  });
  EXPECT_EQ(p.stats().errors(), 0u);
  EXPECT_EQ(p.stats().sum_warnings, 0u);
  ASSERT_TRUE(vv);
  EXPECT_EQ(vv->vendor, "Hokuyo Automatic Co.,Ltd.");
  EXPECT_EQ(vv->firmware, "3.1.00(18/Jan./2007)");
  EXPECT_EQ(vv->serial, "H0614967");
  ASSERT_TRUE(pp);
  EXPECT_EQ(pp->model, "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
  EXPECT_EQ(pp->dmin_mm, 20);
  EXPECT_EQ(pp->dmax_mm, 5600);
  EXPECT_EQ(pp->ares, 1024);
  EXPECT_EQ(pp->amin, 44);
  EXPECT_EQ(pp->amax, 725);
  EXPECT_EQ(pp->afrt, 384);
  EXPECT_EQ(pp->scan_rpm, 600);
  ASSERT_TRUE(ii);
  EXPECT_FALSE(ii->laser_on());
  EXPECT_EQ(ii->time, "081615");
  EXPECT_EQ(ii->status, "Sensor works well.");
  EXPECT_EQ(ii->motor_speed, "Initial(600[rpm])<-Default setting by user");
}

TEST(ScipReplyParser, SerialSumFailureIsOnlyAWarning) {
  std::string vv(kA6Vv);
  vv.replace(vv.find("967;V"), 5, "967;W");
  ReplyParser p;
  std::optional<VersionInfo> info;
  bool intact = false;
  p.feed_all(std::span<const char>(vv), [&](const Reply& r) {
    info = decode_vv(r);
    intact = r.intact();
  });
  EXPECT_EQ(p.stats().sum_warnings, 1u);
  EXPECT_EQ(p.stats().bad_sum, 0u);
  EXPECT_TRUE(intact);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->serial, "H0614967");
}

TEST(ScipReplyParser, PpSumFailureIsAnError) {
  std::string pp(kA6Pp);
  pp.replace(pp.find("DMIN:20;4"), 9, "DMIN:20;5");
  ReplyParser p;
  bool decoded = true;
  p.feed_all(std::span<const char>(pp),
             [&](const Reply& r) { decoded = decode_pp(r).has_value(); });
  EXPECT_EQ(p.stats().bad_sum, 1u);
  EXPECT_FALSE(decoded);
}

TEST(ScipReplyParser, OneCharStatuses) {
  ReplyParser p;
  const auto seen = parse_all(p, "SCIP2.0\n0\n\nQT\nE\n\n");
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].echo, "SCIP2.0");
  EXPECT_EQ(seen[0].status, "0");
  EXPECT_EQ(seen[1].status, "E");
  EXPECT_EQ(p.stats().errors(), 0u);
}

TEST(ScipReplyParser, Tm1Time) {
  ReplyParser p;
  std::optional<std::uint32_t> t;
  const std::string_view in = "TM1\n00P\n01>8G\n\n";  // A5: 5000 ms
  p.feed_all(std::span<const char>(in), [&](const Reply& r) { t = decode_tm1(r); });
  EXPECT_EQ(t, 5000u);
}

TEST(ScipReplyParser, ByteByByteAndRandomChunksEqualWhole) {
  std::string stream = std::string(kA9Reply) + std::string(kA6Vv) + std::string(kA6Pp) +
                       "garbage!\n" + std::string(kA6Ii) + "QT\n00P\n\n";
  ReplyParser whole;
  const auto expected = parse_all(whole, stream);
  ASSERT_EQ(expected.size(), 6u);

  ReplyParser bytewise;
  std::vector<Seen> got;
  for (char c : stream) {
    bytewise.feed_all(std::span<const char>(&c, 1),
                      [&](const Reply& r) { got.push_back(copy(r)); });
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(bytewise.stats().garbage_lines, whole.stats().garbage_lines);

  std::mt19937 rng(11);
  for (int round = 0; round < 50; ++round) {
    ReplyParser chunked;
    std::vector<Seen> got2;
    std::size_t i = 0;
    while (i < stream.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 40, stream.size() - i);
      chunked.feed_all(std::span<const char>(stream.data() + i, n),
                       [&](const Reply& r) { got2.push_back(copy(r)); });
      i += n;
    }
    EXPECT_EQ(got2, expected);
  }
}

TEST(ScipReplyParser, ToleratesCrLf) {
  std::string crlf;
  for (char c : kA9Reply) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  ReplyParser a;
  ReplyParser b;
  const auto lf = parse_all(a, kA9Reply);
  EXPECT_EQ(parse_all(b, crlf), lf);
  EXPECT_EQ(b.stats().errors(), 0u);
}

TEST(ScipReplyParser, GarbageLineBeforeReplyIsSkipped) {
  ReplyParser p;
  const auto seen = parse_all(p, "#!noise 123\nQT\n00P\n\n");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].echo, "QT");
  EXPECT_EQ(p.stats().garbage_lines, 1u);
}

TEST(ScipReplyParser, EchoLikeGarbageIsReanchored) {
  ReplyParser p;
  const auto seen = parse_all(p, "NOISE\nBM\n00P\n\n");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].echo, "BM");
  EXPECT_TRUE(seen[0].status_sum_ok);
  EXPECT_EQ(p.stats().garbage_lines, 1u);
  EXPECT_EQ(p.stats().bad_status, 0u);
}

TEST(ScipReplyParser, OverlongLineBetweenRepliesIsDropped) {
  ReplyParser p;
  const std::string in = std::string(300, 'x') + "\nQT\n00P\n\n";
  const auto seen = parse_all(p, in);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].echo, "QT");
  EXPECT_EQ(p.stats().overlong_lines, 1u);
}

TEST(ScipReplyParser, OverlongLineInsideReplyResyncsAtEmptyLine) {
  ReplyParser p;
  const std::string in = "MD0044072501000\n99b\n0N90W\n" + std::string(500, '0') +
                         "\n0000\n\nQT\n00P\n\n";
  const auto seen = parse_all(p, in);
  ASSERT_EQ(seen.size(), 1u);  // the broken block is gone, QT survives
  EXPECT_EQ(seen[0].echo, "QT");
  EXPECT_EQ(p.stats().overlong_lines, 1u);
  EXPECT_GT(p.stats().discarded_bytes, 500u);
}

TEST(ScipReplyParser, TooManyLinesIsAnOverlongReply) {
  std::string in = "MD0044072501000\n99b\n";
  for (int i = 0; i < 60; ++i) append_data_line(in, "0000");
  in += "\nQT\n00P\n\n";
  ReplyParser p;
  const auto seen = parse_all(p, in);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].echo, "QT");
  EXPECT_EQ(p.stats().overlong_replies, 1u);
}

TEST(ScipReplyParser, BadStatusSumIsFlagged) {
  ReplyParser p;
  const auto seen = parse_all(p, "QT\n00Q\n\n");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_FALSE(seen[0].status_sum_ok);
  EXPECT_EQ(p.stats().bad_status, 1u);
}

TEST(ScipReplyParser, MalformedStatusResyncs) {
  ReplyParser p;
  const auto seen = parse_all(p, "QT\n00\n1234\n\nBM\n00P\n\n");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].echo, "BM");
  EXPECT_EQ(p.stats().bad_status, 1u);
}

TEST(ScipReplyParser, BadDataSumFailsTheScan) {
  std::string block(kA9Reply.substr(kA9Reply.find("MD0384038601000")));
  block.replace(block.find("DhI"), 3, "DhJ");
  ReplyParser p;
  DecodeError e = DecodeError::kNone;
  p.feed_all(std::span<const char>(block), [&](const Reply& r) {
    LaserScan s;
    e = decode_scan(r, s);
  });
  EXPECT_EQ(p.stats().bad_sum, 1u);
  EXPECT_EQ(e, DecodeError::kNotIntact);
}

TEST(ScipReplyParser, DecodeDetectsLengthStatusAndHardwareErrors) {
  std::string shortblock = "MD0384038601000\n99b\n0N90W\n";
  append_data_line(shortblock, "0?X0CB1D");  // one char missing, but its sum is right
  shortblock += '\n';
  const std::string wrongstatus = "MD0384038601000\n00P\n0N90W\n0?X0CB1DhI\n\n";
  const std::string hardware = "MD0384038601000\n50U\n\n";
  ASSERT_EQ(sum("50"), 'U');
  std::vector<DecodeError> errs;
  ReplyParser p;
  p.feed_all(std::span<const char>(shortblock + wrongstatus + hardware), [&](const Reply& r) {
    LaserScan s;
    errs.push_back(decode_scan(r, s));
  });
  EXPECT_EQ(errs, (std::vector<DecodeError>{DecodeError::kLengthMismatch, DecodeError::kBadStatus,
                                            DecodeError::kBadStatus}));
  EXPECT_EQ(p.stats().hardware_errors, 1u);
}

// Encode random scans (MD/MS/GD/GS, any cluster, lines straddling values), parse and decode.
TEST(ScipScanRoundTrip, RandomScans) {
  std::mt19937 rng(2024);
  const Command commands[] = {Command::kMD, Command::kMS, Command::kGD, Command::kGS};
  int straddled = 0;
  for (int round = 0; round < 400; ++round) {
    const Command c = commands[rng() % 4];
    ScanParams prm;
    prm.start = static_cast<std::uint16_t>(rng() % 769);
    prm.end = static_cast<std::uint16_t>(prm.start + rng() % (769 - prm.start));
    prm.cluster = static_cast<std::uint8_t>(round % 3 == 0 ? rng() % 100 : 1 + rng() % 4);
    const bool streaming = is_streaming_command(c);
    prm.interval = streaming ? static_cast<std::uint8_t>(rng() % 10) : 0;
    prm.count = streaming ? static_cast<std::uint8_t>(rng() % 100) : 0;
    const int width = range_width(c);
    const std::uint32_t max = width == 2 ? 4095 : 5600;

    std::vector<std::uint16_t> by_step(769);
    for (auto& r : by_step) r = static_cast<std::uint16_t>(rng() % (max + 1));
    std::vector<std::uint16_t> values(769);
    const std::size_t n = cluster_ranges(by_step, prm, kUrg04lxDminMm, values);
    ASSERT_EQ(n, static_cast<std::size_t>(scan_value_count(prm)));
    if (n * static_cast<std::size_t>(width) > 64 && (64 % width) != 0) ++straddled;

    std::string echo = encode_request(Request{c, prm, 0, 0, "r" + std::to_string(round)});
    echo.pop_back();
    if (streaming) echo = scan_block_echo(echo, prm.count);
    const std::uint32_t ts = static_cast<std::uint32_t>(rng()) & 0xFFFFFF;
    std::string bytes;
    append_scan_reply(bytes, echo, streaming ? kStatusScanData : kStatusOk, ts,
                      std::span<const std::uint16_t>(values.data(), n), width);

    ReplyParser p;
    LaserScan scan;
    ScanInfo info;
    DecodeError e = DecodeError::kBadEcho;
    p.feed_all(std::span<const char>(bytes),
               [&](const Reply& r) { e = decode_scan(r, scan, &info); });
    ASSERT_EQ(e, DecodeError::kNone) << echo << ": " << to_string(e);
    EXPECT_EQ(scan.sensor_ms, ts);
    EXPECT_EQ(scan.first_step, prm.start);
    ASSERT_EQ(scan.count, prm.end - prm.start + 1);
    EXPECT_EQ(info.value_count, static_cast<int>(n));
    EXPECT_EQ(info.echo.tag, "r" + std::to_string(round));
    const int cl = prm.cluster == 0 ? 1 : prm.cluster;
    for (int i = 0; i < scan.count; ++i) {
      ASSERT_EQ(scan.ranges_mm[static_cast<std::size_t>(i)],
                values[static_cast<std::size_t>(i / cl)])
          << echo << " step " << i;
    }
  }
  EXPECT_GT(straddled, 100);  // the case that matters was exercised
}

TEST(ScipClusterRanges, MinimumValidValuePerGroup) {
  const std::uint16_t by_step[] = {500, 300, 7, 1, 2, 900, 40};
  std::uint16_t out[3] = {};
  const std::size_t n = cluster_ranges(by_step, ScanParams{0, 6, 3, 0, 0}, 20, out);
  ASSERT_EQ(n, 3u);
  EXPECT_EQ(out[0], 300);  // min of 500, 300, (7 is an error code)
  EXPECT_EQ(out[1], 900);  // 1, 2 are error codes
  EXPECT_EQ(out[2], 40);   // the partial last group
  const std::uint16_t errors_only[] = {7, 1};
  EXPECT_EQ(cluster_ranges(errors_only, ScanParams{0, 1, 2, 0, 0}, 20, out), 1u);
  EXPECT_EQ(out[0], 1);  // no valid value: the smallest error code
}

TEST(ScipReplyParser, RandomBytesNeverBreakInvariants) {
  std::mt19937 rng(99);
  const std::string alphabet = "\n\n\n\r0P9bMDQTE;:GS?X0123abcxyz ";
  ReplyParser p;
  std::uint64_t delivered = 0;
  for (int i = 0; i < 2000; ++i) {
    std::string s(static_cast<std::size_t>(rng() % 300), ' ');
    for (char& c : s)
      c = rng() % 8 == 0 ? static_cast<char>(rng()) : alphabet[rng() % alphabet.size()];
    p.feed_all(std::span<const char>(s), [&](const Reply& r) {
      ++delivered;
      EXPECT_GE(r.echo().size(), 2u);
      EXPECT_LE(r.line_count(), kMaxReplyLines);
      LaserScan scan;
      (void)decode_scan(r, scan);
      (void)decode_vv(r);
      (void)decode_pp(r);
      (void)decode_ii(r);
    });
  }
  EXPECT_EQ(delivered, p.stats().replies);
  EXPECT_GT(p.stats().errors(), 0u);
}

}  // namespace
}  // namespace eyecontact::scip
