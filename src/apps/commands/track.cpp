// `eyecontact track CAPTURE [--config FILE] [--json] [--seed N]`: runs the body tracker (BTM,
// EllipseBodyTracker) offline over a raw laser capture — the bytes a URG-04LX sends while
// streaming MD/MS scans, exactly as on the wire — and prints the tracked bodies of every scan in
// the room frame. The tracker is the daemon's: BodyTrackerParams::from_config of the same config
// (frames.laser, body.*, sim.seed), so a replay of a session's laser.scip with its config.yaml
// gives the session's body records. The capture may start anywhere (mid block); the SCIP parser
// resynchronises and damaged blocks are counted, never fatal.
// Exit 0 ok, 1 the capture cannot be read, 2 bad flags, 78 a config error.

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"
#include "eyecontact/tracking/ellipse_body_tracker.hpp"
#include "registry.hpp"
#include "tool_config.hpp"

namespace {

struct TrackOptions {
  std::string capture;
  std::string config;
  bool json = false;
  std::optional<std::uint64_t> seed;  // default: the config's sim.seed, as the daemon
};

// The sensor's 24-bit millisecond clock (A7) made monotonic: forward steps are taken modulo
// 2^24 (so the wrap every ~4.66 h is invisible); a step that looks backwards (more than half the
// range, e.g. a timer reset by RS) adds nothing, so the output never goes back in time.
class TimestampUnwrapper {
 public:
  static constexpr std::uint32_t kMask = 0xFFFFFFu;
  static constexpr std::uint32_t kHalf = 0x800000u;

  std::uint64_t operator()(std::uint32_t raw) {
    raw &= kMask;
    if (!have_) {
      have_ = true;
      value_ = raw;
    } else {
      const std::uint32_t step = (raw - last_) & kMask;
      if (step < kHalf) {
        value_ += step;
      } else {
        ++backward_jumps_;
      }
    }
    last_ = raw;
    return value_;
  }
  std::uint64_t backward_jumps() const { return backward_jumps_; }

 private:
  bool have_ = false;
  std::uint32_t last_ = 0;
  std::uint64_t value_ = 0;
  std::uint64_t backward_jumps_ = 0;
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Rounded to `decimals` places (mm / 0.01°): the dump then prints short numbers.
double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

nlohmann::ordered_json scan_json(std::uint64_t timestamp_ms, const eyecontact::BodySet& set) {
  nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < set.count; ++i) {
    const eyecontact::BodyEstimate& b = set.bodies[i];
    bodies.push_back(nlohmann::ordered_json{{"id", b.id},
                      {"x", rounded(b.pose.x_m, 4)},
                      {"y", rounded(b.pose.y_m, 4)},
                      {"theta_deg", rounded(eyecontact::rad_to_deg(b.pose.yaw_rad), 2)},
                      {"distance", rounded(b.distance_m, 4)},
                      {"confidence", rounded(b.confidence, 3)}});
  }
  return nlohmann::ordered_json{{"timestamp_ms", timestamp_ms}, {"bodies", std::move(bodies)}};
}

std::string scan_text(std::uint64_t timestamp_ms, const eyecontact::BodySet& set) {
  std::string line = fmt::format("t={} ms", timestamp_ms);
  if (set.count == 0) return line + "  no bodies";
  for (std::size_t i = 0; i < set.count; ++i) {
    const eyecontact::BodyEstimate& b = set.bodies[i];
    line += fmt::format("  #{} x={:.3f} y={:.3f} theta={:.1f} deg d={:.3f} m", b.id, b.pose.x_m,
                        b.pose.y_m, eyecontact::rad_to_deg(b.pose.yaw_rad), b.distance_m);
  }
  return line;
}

int run_track(const TrackOptions& o) {
  using namespace eyecontact;
  const std::string me = "eyecontact track";

  const std::optional<Config> loaded = apps::load_tool_config(o.config);
  if (!loaded) return eyecontact::kExitConfig;
  const Config& config = *loaded;

  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(o.capture.c_str(), "rb"));
  if (!file) {
    std::cerr << me << ": cannot open '" << o.capture << "': " << std::strerror(errno) << "\n";
    return eyecontact::kExitFailure;
  }

  // The daemon's tracker, exactly: the same mapping from the same config.
  BodyTrackerParams params = BodyTrackerParams::from_config(config);
  if (o.seed) params.seed = *o.seed;
  EllipseBodyTracker tracker(params);

  scip::ReplyParser parser;
  TimestampUnwrapper unwrap;
  LaserScan scan;
  BodySet bodies;
  std::uint64_t scans = 0, dropped = 0, other_replies = 0, body_observations = 0;
  std::set<std::uint32_t> ids;

  const auto on_reply = [&](const scip::Reply& reply) {
    const scip::DecodeError err = scip::decode_scan(reply, scan);
    if (err == scip::DecodeError::kNotAScan) {
      // Acknowledgements (the MD echo with status 00), other commands' replies: not scans.
      ++other_replies;
      return;
    }
    // The tracker indexes by step: a scan claiming steps beyond the sensor's 769 is damaged.
    if (err != scip::DecodeError::kNone ||
        static_cast<std::size_t>(scan.first_step) + scan.count > LaserScan::kMaxSteps) {
      ++dropped;
      return;
    }
    const std::uint64_t t_ms = unwrap(scan.sensor_ms);
    scan.stamp = std::chrono::milliseconds(static_cast<std::int64_t>(t_ms));
    scan.seq = static_cast<std::uint32_t>(scans);
    tracker.update(scan, bodies);
    ++scans;
    body_observations += bodies.count;
    for (std::size_t i = 0; i < bodies.count; ++i) ids.insert(bodies.bodies[i].id);
    if (o.json) {
      std::cout << scan_json(t_ms, bodies).dump() << "\n";
    } else {
      std::cout << scan_text(t_ms, bodies) << "\n";
    }
  };

  // Chunks keep memory flat for captures of any length; the parser carries partial replies over.
  std::vector<char> chunk(64 * 1024);
  std::uint64_t bytes = 0;
  for (;;) {
    const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), file.get());
    if (n > 0) {
      bytes += n;
      parser.feed_all(std::span<const char>(chunk.data(), n), on_reply);
    }
    if (n < chunk.size()) {
      if (std::ferror(file.get()) != 0) {
        std::cout.flush();
        std::cerr << me << ": cannot read '" << o.capture << "': " << std::strerror(errno)
                  << "\n";
        return eyecontact::kExitFailure;
      }
      break;  // end of file
    }
  }
  std::cout.flush();

  const scip::ReplyParser::Stats& ps = parser.stats();
  std::cerr << fmt::format(
      "{}: {} bytes, {} scans, {} dropped (bad blocks), {} other replies; parser: {} errors "
      "({} garbage lines, {} bad sums, {} bad status, {} overlong), {} bytes discarded; "
      "{} clock jumps back; bodies seen: {} distinct ids, {} body observations\n",
      me, bytes, scans, dropped, other_replies, ps.errors(), ps.garbage_lines, ps.bad_sum,
      ps.bad_status, ps.overlong_lines + ps.overlong_replies, ps.discarded_bytes,
      unwrap.backward_jumps(), ids.size(), body_observations);
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_track) {
  static TrackOptions o;
  auto* cmd = root.add_subcommand(
      "track", "run the body tracker over a raw URG-04LX capture; one line per scan");
  cmd->add_option("CAPTURE", o.capture,
                  "raw capture: the bytes the URG-04LX sent while streaming MD/MS scans")
      ->required();
  cmd->add_option("--config", o.config,
                  "YAML config: frames.laser (the laser pose in the room frame) and body.* "
                  "shape the tracker as in the daemon; a session's config.yaml replays it. "
                  "Default: the embedded robot config");
  cmd->add_flag("--json", o.json,
                "one JSON object per scan: {timestamp_ms, bodies: [{id, x, y, theta_deg, "
                "distance, confidence}]}");
  cmd->add_option("--seed", o.seed,
                  "seed of the particle filters (default: the config's sim.seed, as the daemon; "
                  "same seed, same output)");
  cmd->footer(
      "\nThe capture may start mid-block; damaged blocks and garbage are skipped and counted in "
      "a summary line on stderr. timestamp_ms is the sensor's 24-bit clock, unwrapped (monotonic "
      "across the 2^24 ms wrap). Positions in metres, room frame. A side file CAPTURE.times "
      "(host receive times) is ignored: the tracker runs on the sensor's own timestamps.\n"
      "Exit codes: 0 ok; 1 the capture cannot be read; 2 bad command line; 78 config error.");
  cmd->callback([&ctx] { ctx.exit_code = run_track(o); });
}
