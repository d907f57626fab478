// EyeDisplay's render thread (label `threaded`, run under TSan): headless with a configured but
// absent display, the loop thread feeding commands while the eye thread renders and records;
// the video is readable by cv::VideoCapture with one frame per slot at 30 Hz.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include <opencv2/videoio.hpp>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/output/eye_display.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::output {
namespace {

using test_support::TempDir;

EyeDisplayParams small_params(const std::string& video = {}) {
  EyeDisplayParams p;
  p.renderer.width_px = 320;
  p.renderer.height_px = 180;
  p.fps = 30.0;
  p.display = "none";
  p.video_path = video;
  return p;
}

TEST(EyeDisplay, ThreadedHeadlessRunRecordsAtTheFrameRate) {
  TempDir dir;
  const std::string video = dir.path() + "/eyes.avi";
  EyeDisplayParams p = small_params(video);
  p.display = ":987";  // configured but absent: a warning, then headless
  SteadyClock clock;
  EyeDisplay d(p, clock);
  d.start();
  const Nanos t0 = clock.now();
  // The loop: 100 Hz gaze sweep, one BLINK action.
  std::atomic<bool> done{false};
  std::thread loop([&] {
    int k = 0;
    while (!done.load()) {
      EyeCommand c;
      c.gaze_pan_rad = 0.5 * std::sin(0.1 * k);
      c.blink = k >= 20;
      c.blink_seq = 1;
      c.stamp = clock.now();
      d.command(c);
      ++k;
      clock.sleep_until(clock.now() + std::chrono::milliseconds(10));
    }
  });
  clock.sleep_until(t0 + std::chrono::milliseconds(1500));
  done = true;
  loop.join();
  d.stop();
  const double elapsed_s = to_seconds(clock.now() - t0);
  const EyeDisplayStats s = d.stats();
  EXPECT_FALSE(s.window_open);
  EXPECT_GT(s.commands, 20u);
  EXPECT_EQ(s.blinks, 1u);
  // Every slot is in the video, rendered or repeated.
  EXPECT_EQ(s.video_frames, s.frames_rendered + std::min<std::uint64_t>(s.frames_dropped, 1000));
  EXPECT_NEAR(static_cast<double>(s.video_frames), elapsed_s * 30.0, 4.0);
  EXPECT_GT(s.max_render_ms, 0.0);
  cv::VideoCapture cap(video);
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) ++frames;
  EXPECT_EQ(static_cast<std::uint64_t>(frames), s.video_frames);
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 30.0, 0.01);
}

TEST(EyeDisplay, StopWithoutStartAndTwiceIsHarmless) {
  SteadyClock clock;
  EyeDisplay d(small_params(), clock);
  d.stop();
  d.start();
  d.stop();
  d.stop();
  EXPECT_GE(d.stats().frames_rendered, 1u);
}

}  // namespace
}  // namespace eyecontact::output
