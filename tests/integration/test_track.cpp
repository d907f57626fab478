// Runs the real `eyecontact track` over raw URG-04LX captures made by the sensor model (UrgModel
// streaming MD blocks of a ray-cast scene): resync after a cut, garbage, a damaged block, the
// 24-bit clock wrap, the room frame of the config's laser pose, and the exit codes.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"
#include "test_support/events.hpp"
#include "test_support/process.hpp"
#include "test_support/scan_synth.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
using test_support::Process;

const std::string kTool = EYECONTACT_PATH;
const std::string kDaemon = EYECONTACTD_PATH;
constexpr std::uint32_t kWrap = 1u << 24;

// The URG sees the synthesiser's room and bodies: steps 44..725 ray-cast, the rest no echo.
class SynthSource final : public scip::RangeSource {
 public:
  SynthSource(Pose2 laser, std::vector<test::SynthBody> bodies, std::uint64_t seed)
      : synth_(laser, test::SynthRoom{}, seed), bodies_(std::move(bodies)) {}
  void fill(std::span<std::uint16_t> ranges_by_step, Nanos) override {
    const LaserScan s = synth_.scan(bodies_, k_++);
    std::fill(ranges_by_step.begin(), ranges_by_step.end(), std::uint16_t{0});
    for (std::size_t i = 0; i < s.count; ++i) {
      const std::size_t step = s.first_step + i;
      if (step < ranges_by_step.size()) ranges_by_step[step] = s.ranges_mm[i];
    }
  }

 private:
  test::ScanSynth synth_;
  std::vector<test::SynthBody> bodies_;
  std::uint32_t k_ = 0;
};

// What the sensor sends after "MD0044072501000" for `scans` revolutions, its clock starting at
// `boot_timer_ms`: the acknowledgement, then one block per scan.
std::string stream_capture(Pose2 laser, const test::SynthBody& body, int scans,
                           std::uint32_t boot_timer_ms) {
  SynthSource scene(laser, {body}, 1234);
  scip::UrgModelConfig cfg;
  cfg.boot_in_scip2 = true;
  cfg.boot_timer_ms = boot_timer_ms;
  scip::UrgModel model(cfg, scene);
  scip::ScanParams p;
  p.start = static_cast<std::uint16_t>(scip::kUrg04lxFirstMeasuredStep);
  p.end = static_cast<std::uint16_t>(scip::kUrg04lxLastMeasuredStep);
  p.cluster = 1;
  p.interval = 0;
  p.count = 0;
  const std::string request = scip::encode_request(scip::Request::md(p));
  model.receive(std::string_view(request), Nanos{0});
  std::string out = model.take_output();
  for (int k = 1; k <= scans; ++k) {
    model.advance(scip::kUrg04lxScanPeriod * k);
    out += model.take_output();
  }
  EXPECT_EQ(model.stats().scan_blocks, static_cast<std::uint64_t>(scans));
  return out;
}

// Where the n-th (0-based) reply ends (just after its empty line).
std::size_t end_of_reply(const std::string& bytes, int n) {
  std::size_t pos = 0;
  for (int i = 0; i <= n; ++i) {
    pos = bytes.find("\n\n", pos);
    if (pos == std::string::npos) return std::string::npos;
    pos += 2;
  }
  return pos;
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    EXPECT_NO_THROW(lines.push_back(nlohmann::json::parse(line))) << line;
  }
  return lines;
}

// The number just before `what` in the summary line ("58 scans" → 58).
std::uint64_t summary_number(const std::string& err, const std::string& what) {
  const std::size_t at = err.find(" " + what);
  std::size_t begin = at;
  while (at != std::string::npos && begin > 0 &&
         std::isdigit(static_cast<unsigned char>(err[begin - 1])) != 0) {
    --begin;
  }
  if (at == std::string::npos || begin == at) {
    ADD_FAILURE() << "no '<number> " << what << "' in: " << err;
    return 0;
  }
  return std::stoull(err.substr(begin, at - begin));
}

double facing(double x, double y, Pose2 laser) {
  return std::atan2(laser.y_m - y, laser.x_m - x);
}

struct ToolRun {
  int code = -1;
  std::string out, err;
};
ToolRun run_tool(const std::vector<std::string>& args) {
  Process p(kTool, args);
  ToolRun r;
  r.code = p.wait_exit(60s);
  r.out = p.out();
  r.err = p.err();
  return r;
}

// The robot's default config has the laser at the room origin, facing +x.
TEST(Track, FindsThePersonInACaptureCutMidBlockWithGarbageAcrossTheClockWrap) {
  test_support::TempDir dir;
  const Pose2 laser{0.0, 0.0, 0.0};
  const double x = 1.6, y = 0.4;
  const test::SynthBody person{x, y, facing(x, y, laser)};
  const int kScans = 60;
  // 2.5 s before the 24-bit wrap: the wrap falls in the middle of the capture.
  std::string bytes = stream_capture(laser, person, kScans, kWrap - 2500);
  ASSERT_GT(bytes.size(), 64u * 1024u);  // longer than one read chunk of the tool
  ASSERT_EQ(bytes.substr(0, 2), "MD");
  // Start mid-block: the first 100 bytes (the acknowledgement and the start of block 1) are lost.
  bytes.erase(0, 100);
  // A garbage line between two blocks, and one inside a later block (that block must go).
  const std::size_t between = end_of_reply(bytes, 20);
  ASSERT_NE(between, std::string::npos);
  bytes.insert(between, "#!garbage from a noisy line, not SCIP!#\n");
  std::size_t inside = end_of_reply(bytes, 40);
  ASSERT_NE(inside, std::string::npos);
  for (int line = 0; line < 5; ++line) inside = bytes.find('\n', inside) + 1;
  bytes.insert(inside, "XXXXXXXXXXXXXXX\n");
  const std::string capture = dir.path() + "/scans.urg";
  write_file(capture, bytes);

  const ToolRun r = run_tool({"track", capture, "--json", "--seed", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> lines = json_lines(r.out);
  // Every complete, intact block is a scan: all but the cut first one and the damaged one.
  EXPECT_EQ(lines.size(), static_cast<std::size_t>(kScans - 2));
  EXPECT_EQ(summary_number(r.err, "dropped"), 1u) << r.err;
  EXPECT_EQ(summary_number(r.err, "scans"), lines.size());
  EXPECT_GE(summary_number(r.err, "garbage lines"), 1u) << r.err;

  std::uint64_t prev = 0;
  bool before_wrap = false, after_wrap = false;
  double worst = 0.0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const nlohmann::json& j = lines[k];
    ASSERT_TRUE(j.contains("timestamp_ms") && j.contains("bodies")) << j.dump();
    const auto t = j["timestamp_ms"].get<std::uint64_t>();
    if (k > 0) {
      EXPECT_GT(t, prev) << "scan " << k;
      EXPECT_LE(t - prev, 300u) << "scan " << k;  // 100 ms apart, 200 around the dropped one
    }
    prev = t;
    (t < kWrap ? before_wrap : after_wrap) = true;
    if (k < 10) continue;  // born after a few scans, then converged
    ASSERT_EQ(j["bodies"].size(), 1u) << "scan " << k << ": " << j.dump();
    const nlohmann::json& b = j["bodies"][0];
    EXPECT_EQ(b["id"].get<int>(), 1);
    const double bx = b["x"].get<double>(), by = b["y"].get<double>();
    worst = std::max(worst, std::hypot(bx - x, by - y));
    EXPECT_NEAR(b["distance"].get<double>(), std::hypot(bx, by), 1e-3);
    const double dtheta = angle_diff(deg_to_rad(b["theta_deg"].get<double>()), person.theta_rad);
    EXPECT_LT(std::abs(dtheta), deg_to_rad(15.0)) << "scan " << k;
  }
  EXPECT_TRUE(before_wrap);
  EXPECT_TRUE(after_wrap);
  std::printf("[ measured ] track: %zu scans, max position error %.1f mm\n%s\n%s\n%s",
              lines.size(), worst * 1000.0, lines.front().dump().c_str(),
              lines.back().dump().c_str(), r.err.c_str());
  EXPECT_LT(worst, 0.05);
  EXPECT_NE(r.err.find("bodies seen: 1"), std::string::npos) << r.err;
}

// The laser pose comes from --config: positions are in the room frame, not the laser's.
TEST(Track, ReportsBodiesInTheRoomFrameOfTheConfiguredLaserPose) {
  test_support::TempDir dir;
  const Pose2 laser{0.3, -0.2, deg_to_rad(15.0)};
  const double x = 2.0, y = 0.5;
  const test::SynthBody person{x, y, facing(x, y, laser)};
  const std::string capture = dir.path() + "/scans.urg";
  write_file(capture, stream_capture(laser, person, 30, 1000));
  const std::string config = dir.path() + "/laser.yaml";
  write_file(config, "frames:\n  laser: {x_m: 0.3, y_m: -0.2, yaw_deg: 15}\n");

  const ToolRun r = run_tool({"track", capture, "--config", config, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 30u);
  for (std::size_t k = 10; k < lines.size(); ++k) {
    ASSERT_EQ(lines[k]["bodies"].size(), 1u) << lines[k].dump();
    const nlohmann::json& b = lines[k]["bodies"][0];
    const double bx = b["x"].get<double>(), by = b["y"].get<double>();
    EXPECT_LT(std::hypot(bx - x, by - y), 0.05) << lines[k].dump();
    EXPECT_NEAR(b["distance"].get<double>(), std::hypot(bx - laser.x_m, by - laser.y_m), 1e-3);
  }
  // Same capture, same seed, same output; the human form has one line per scan too.
  const ToolRun again = run_tool({"track", capture, "--config", config, "--json"});
  EXPECT_EQ(again.out, r.out);
  const ToolRun human = run_tool({"track", capture, "--config", config});
  ASSERT_EQ(human.code, 0) << human.err;
  EXPECT_EQ(std::count(human.out.begin(), human.out.end(), '\n'), 30);
  EXPECT_NE(human.out.find("#1 x=2.0"), std::string::npos) << human.out;
}

// The daemon and `eyecontact track` build their tracker through one function
// (BodyTrackerParams::from_config): a simulated session's laser capture, replayed with the
// session's config.yaml, gives the session's `body` records scan by scan. The config moves
// body.* and the seed off their defaults, so a tool that ignored them would track otherwise.
TEST(Track, ReplayOfASessionsCaptureGivesTheDaemonsBodyRecords) {
  test_support::TempDir dir;
  const std::string cfg = dir.path() + "/replay.yaml";
  write_file(cfg,
             "session: {log_dir: logs, observe_s: 60}\n"
             "body: {particles: 250, shoulder_semi_axis_m: 0.21, sigma_d_m: 0.04, birth_scans: 4}\n"
             "output:\n  speech: {playback: false}\n"
             "sim: {seed: 7}\n");
  Process d(kDaemon, {"--config", cfg, "--sim", "--fast", "--duration", "12", "--session", "s"},
            {}, dir.path());
  ASSERT_EQ(d.wait_exit(120s), 0) << d.err();
  const std::filesystem::path folder = std::filesystem::path(dir.path()) / "logs" / "s";

  // The daemon's body records, grouped by scan (one record per body, the scan's time).
  std::map<double, std::vector<nlohmann::json>> by_scan;
  for (const nlohmann::json& e : test_support::read_events(folder / "events.jsonl"))
    if (e["type"] == "body") by_scan[e["t"].get<double>()].push_back(e);
  std::vector<std::vector<nlohmann::json>> daemon;
  for (auto& [t, bodies] : by_scan) daemon.push_back(std::move(bodies));
  ASSERT_GE(daemon.size(), 80u);  // 10 scans/s for 12 s, less the births

  const ToolRun r = run_tool({"track", (folder / "laser.scip").string(), "--config",
                              (folder / "config.yaml").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<nlohmann::json> replay;
  for (nlohmann::json& line : json_lines(r.out))
    if (!line["bodies"].empty()) replay.push_back(std::move(line));
  ASSERT_EQ(replay.size(), daemon.size()) << r.err;
  for (std::size_t k = 0; k < daemon.size(); ++k) {
    const nlohmann::json& bodies = replay[k]["bodies"];
    ASSERT_EQ(bodies.size(), daemon[k].size()) << "scan " << k << ": " << replay[k].dump();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const nlohmann::json& a = daemon[k][i];
      const nlohmann::json& b = bodies[i];
      // The record rounds to mm and 0.1°, the tool to 0.1 mm and 0.01°.
      EXPECT_EQ(a["id"], b["id"]) << k;
      EXPECT_NEAR(a["x"].get<double>(), b["x"].get<double>(), 6e-4) << k;
      EXPECT_NEAR(a["y"].get<double>(), b["y"].get<double>(), 6e-4) << k;
      const double dth = std::remainder(a["theta_deg"].get<double>() - b["theta_deg"].get<double>(), 360.0);
      EXPECT_LT(std::abs(dth), 0.06) << k << ": " << a.dump() << " vs " << b.dump();
    }
  }
  // A different seed is a different filter: the identity above is not a coincidence.
  const ToolRun other = run_tool({"track", (folder / "laser.scip").string(), "--config",
                                  (folder / "config.yaml").string(), "--json", "--seed", "8"});
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(other.out, r.out);
}

TEST(Track, GarbageOnlyIsNotACrash) {
  test_support::TempDir dir;
  std::string noise;
  std::uint32_t v = 12345;
  for (int i = 0; i < 200000; ++i) {
    v = v * 1664525u + 1013904223u;
    noise.push_back(static_cast<char>(v >> 24));
  }
  // …with plausible-looking echoes mixed in.
  for (std::size_t pos = 0; pos < noise.size(); pos += 7919) {
    noise.insert(pos, "\nMD0044072501000\n99b\n");
  }
  const std::string capture = dir.path() + "/noise.urg";
  write_file(capture, noise);
  const ToolRun r = run_tool({"track", capture, "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("bodies seen"), std::string::npos) << r.err;
  const ToolRun empty_file = [&] {
    write_file(dir.path() + "/empty.urg", "");
    return run_tool({"track", dir.path() + "/empty.urg"});
  }();
  EXPECT_EQ(empty_file.code, 0) << empty_file.err;
  EXPECT_EQ(empty_file.out, "");
  EXPECT_NE(empty_file.err.find("0 scans"), std::string::npos) << empty_file.err;
}

TEST(Track, MissingOrUnreadableCaptureExitsOne) {
  test_support::TempDir dir;
  const ToolRun missing = run_tool({"track", dir.path() + "/nope.urg"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nope.urg"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.out, "");
  const ToolRun directory = run_tool({"track", dir.path()});
  EXPECT_EQ(directory.code, 1) << directory.err;
}

TEST(Track, BadFlagsExitTwo) {
  EXPECT_EQ(run_tool({"track", "x.urg", "--no-such-flag"}).code, 2);
  EXPECT_EQ(run_tool({"track", "x.urg", "--seed", "banana"}).code, 2);
  EXPECT_EQ(run_tool({"track"}).code, 2);  // CAPTURE is required
  const ToolRun help = run_tool({"track", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("CAPTURE.times"), std::string::npos) << help.out;
}

TEST(Track, ConfigErrorExits78WithTheConfigErrorText) {
  test_support::TempDir dir;
  const std::string capture = dir.path() + "/scans.urg";
  write_file(capture, "");
  const std::string config = dir.path() + "/bad.yaml";
  write_file(config, "frames:\n  lazer: {x_m: 0.3}\n");
  const ToolRun r = run_tool({"track", capture, "--config", config});
  EXPECT_EQ(r.code, 78);
  EXPECT_NE(r.err.find("lazer"), std::string::npos) << r.err;
  EXPECT_EQ(run_tool({"track", capture, "--config", dir.path() + "/none.yaml"}).code, 78);
}

}  // namespace
}  // namespace eyecontact
