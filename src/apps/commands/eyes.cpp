// `eyecontact eyes`: the robot's CG eyes (EBM) without the daemon — for the images in docs/, the
// lab and the projector set-up.
//   eyecontact eyes --png FILE [--pan-deg X] [--tilt-deg Y] [--closure C]   one frame
//   eyecontact eyes --strip FILE                     the blink frames side by side, labelled
//   eyecontact eyes --window [--display :0] [--duration S] [--video FILE]
//                                                    the full-screen window: the eyes look left,
//                                                    right, up, down, then blink (BLINK action)
// Size, mirror and blink timing come from the config's output.eyes (default: the embedded
// robot config). Exit 0 ok, 1 cannot write / no display, 2 bad flags, 78 config error.

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/media/media.hpp"
#include "eyecontact/output/blink_animation.hpp"
#include "eyecontact/output/eye_display.hpp"
#include "eyecontact/output/eye_renderer.hpp"
#include "registry.hpp"
#include "tool_config.hpp"

namespace {

using namespace eyecontact;
using namespace eyecontact::output;

struct EyesOptions {
  std::string config;
  std::string png;
  std::string strip;
  bool window = false;
  std::string display;
  std::string video;
  double duration_s = 8.0;
  double pan_deg = 0.0;
  double tilt_deg = 0.0;
  double closure = 0.0;
};

EyeRendererParams renderer_params(const EyesConfig& e) {
  EyeRendererParams p;
  p.width_px = e.width_px;
  p.height_px = e.height_px;
  p.mirror = e.mirror;
  p.max_eye_turn_rad = e.max_eye_turn_rad;
  return p;
}

BlinkParams blink_params(const EyesConfig& e) {
  BlinkParams b;
  b.rate_hz = e.blink_rate_hz;
  b.duration_s = e.blink_duration_s;
  return b;
}

bool write_png(const std::string& path, const cv::Mat& img) {
  std::string why;
  const media::Plugin* m = media::plugin(&why);
  if (m == nullptr) {
    std::cerr << "eyecontact eyes: cannot write " << path << ": no media plugin: " << why << "\n";
    return false;
  }
  const bool ok = m->write_image(path, img);
  if (!ok) std::cerr << "eyecontact eyes: cannot write " << path << "\n";
  return ok;
}

// One blink (paper Figs. 5(b)–(d)) as a strip: open, partially closed, closed, partially open,
// open again, each frame labelled with its name and its time within the blink.
cv::Mat blink_strip(const EyesConfig& e) {
  EyeRendererParams p = renderer_params(e);
  // Frames 320 px wide keep the strip readable on a docs page.
  const double scale = 320.0 / p.width_px;
  p.width_px = 320;
  p.height_px = std::max(64, static_cast<int>(std::lround(p.height_px * scale)));
  const EyeRenderer renderer(p);
  const BlinkAnimation blink(blink_params(e));
  const Nanos ph = blink.phase();
  const std::vector<Nanos> times{-ph, ph / 2, ph + ph / 2, 2 * ph + ph / 2, 3 * ph + ph / 2};
  constexpr int kLabel = 28;
  constexpr int kGap = 4;
  const int n = static_cast<int>(times.size());
  cv::Mat strip(p.height_px + kLabel, n * p.width_px + (n - 1) * kGap, CV_8UC3,
                cv::Scalar(255, 255, 255));
  cv::Mat frame;
  for (int i = 0; i < n; ++i) {
    const BlinkFrame f = blink.frame_at(times[i]);
    renderer.render(EyePose{0.0, 0.0, blink.closure_of(f)}, frame);
    const int x = i * (p.width_px + kGap);
    frame.copyTo(strip(cv::Rect(x, 0, p.width_px, p.height_px)));
    const std::string label =
        i == 0 ? "open" : fmt::format("{:.2f} s {}", to_seconds(times[i]), to_string(f));
    cv::putText(strip, label, cv::Point(x + 8, p.height_px + 20), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  }
  return strip;
}

// The window demo: a gaze sweep, then one BLINK action, on the steady clock.
int run_window(const EyesOptions& o, const EyesConfig& e) {
  EyeDisplayParams p;
  p.renderer = renderer_params(e);
  p.blink = blink_params(e);
  p.fps = e.fps;
  p.display = o.display.empty() ? e.display : o.display;
  p.video_path = o.video;
  std::string why;
  if (!EyeDisplay::display_available(p.display, &why) && o.video.empty()) {
    std::cerr << "eyecontact eyes: display " << p.display << " is not available (" << why
              << ") and no --video given\n";
    return eyecontact::kExitFailure;
  }
  SteadyClock clock;
  EyeDisplay display(p, clock);
  display.start();
  const Nanos t0 = clock.now();
  const Nanos end = t0 + from_seconds(o.duration_s);
  // 0–1 s ahead, 1–2 s left, 2–3 s right, 3–4 s up, 4–5 s down, from 5 s: ahead and BLINK.
  const double look = deg_to_rad(35.0);
  const double poses[][2] = {{0, 0}, {look, 0}, {-look, 0}, {0, look}, {0, -look}};
  EyeCommand c;
  for (Nanos now = t0; now < end; now = clock.now()) {
    const auto second = static_cast<int>(to_seconds(now - t0));
    c.gaze_pan_rad = second < 5 ? poses[second][0] : 0.0;
    c.gaze_tilt_rad = second < 5 ? poses[second][1] : 0.0;
    if (second >= 5 && !c.blink) {
      c.blink = true;
      c.blink_seq = 1;
      c.stamp = now;
    }
    display.command(c);
    clock.sleep_until(now + std::chrono::milliseconds(33));
  }
  display.stop();
  const EyeDisplayStats s = display.stats();
  std::cout << fmt::format(
      "eyes: {} frames rendered, {} dropped, {} shown in the window, {} video frames, render "
      "{:.2f} ms (max {:.2f} ms)\n",
      s.frames_rendered, s.frames_dropped, s.frames_shown, s.video_frames,
      s.last_render_ms, s.max_render_ms);
  return 0;
}

int run_eyes(const EyesOptions& o) {
  const std::optional<Config> loaded = apps::load_tool_config(o.config);
  if (!loaded) return eyecontact::kExitConfig;
  const Config& config = *loaded;
  const EyesConfig& e = config.output.eyes;
  if (o.png.empty() && o.strip.empty() && !o.window) {
    std::cerr << "eyecontact eyes: nothing to do: give --png, --strip or --window\n";
    return eyecontact::kExitUsage;
  }
  if (!o.png.empty()) {
    const EyeRenderer renderer(renderer_params(e));
    cv::Mat img;
    renderer.render(EyePose{deg_to_rad(o.pan_deg), deg_to_rad(o.tilt_deg), o.closure}, img);
    if (!write_png(o.png, img)) return eyecontact::kExitFailure;
  }
  if (!o.strip.empty() && !write_png(o.strip, blink_strip(e))) return eyecontact::kExitFailure;
  if (o.window) return run_window(o, e);
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_eyes) {
  static EyesOptions o;
  auto* cmd = root.add_subcommand("eyes", "render the robot's CG eyes (EBM): PNG, blink strip, window");
  cmd->add_option("--config", o.config, "YAML config (output.eyes); default: the embedded robot config");
  cmd->add_option("--png", o.png, "write one frame to this PNG (gaze and closure below)");
  cmd->add_option("--pan-deg", o.pan_deg, "gaze pan for --png, degrees (> 0: toward the robot's left)")
      ->capture_default_str();
  cmd->add_option("--tilt-deg", o.tilt_deg, "gaze tilt for --png, degrees (> 0: up)")
      ->capture_default_str();
  cmd->add_option("--closure", o.closure, "eyelid closure for --png, 0 open … 1 closed")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--strip", o.strip, "write the blink frames side by side to this PNG");
  cmd->add_flag("--window", o.window,
                "show the full-screen eye window: look ahead, left, right, up, down, then BLINK");
  cmd->add_option("--display", o.display, "X display for --window (default: output.eyes.display)");
  cmd->add_option("--duration", o.duration_s, "seconds the window stays up")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  cmd->add_option("--video", o.video, "also record the --window run to this MJPG .avi (works headless)");
  cmd->footer("\nExit codes: 0 ok; 1 cannot write a file or no display; 2 bad command line; 78 "
              "config error.");
  cmd->callback([&ctx] { ctx.exit_code = run_eyes(o); });
}
