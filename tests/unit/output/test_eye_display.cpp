// EyeDisplay, the EBM's shell, stepped on the caller's thread (no render thread): the recorded
// video has every frame and shows the blink, PNG snapshots, the display probe. The threaded runs
// are in test_eye_display_thread.cpp (label `threaded`).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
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

// Mean (red − blue) inside the left eye: skin (eyelid) is much redder than sclera and iris, so
// this survives MJPG compression. Closed ≈ 70, open ≈ 10.
double redness(const cv::Mat& img, const EyeRenderer& r) {
  const EyeLayout& e = r.layout(0);
  double sum = 0;
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      if (std::hypot(x - e.centre.x, y - e.centre.y) > 0.9 * e.radius_px) continue;
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      sum += p[2] - p[0];
      ++n;
    }
  return sum / n;
}

TEST(EyeDisplay, DisplayProbe) {
  std::string why;
  EXPECT_FALSE(EyeDisplay::display_available("none", &why));
  EXPECT_FALSE(EyeDisplay::display_available(":987", &why));
  EXPECT_NE(why.find("/tmp/.X11-unix/X987"), std::string::npos) << why;
  EXPECT_FALSE(EyeDisplay::display_available("garbage", &why));
  EXPECT_NE(why.find("not an X display"), std::string::npos) << why;
}

TEST(EyeDisplay, SteppedRecordingHasEveryFrameAndShowsTheBlink) {
  TempDir dir;
  const std::string video = dir.path() + "/eyes.avi";
  const EyeDisplayParams p = small_params(video);
  const EyeRenderer reference(p.renderer);
  VirtualClock clock;
  {
    EyeDisplay d(p, clock);
    EyeCommand c;
    c.blink = true;
    c.blink_seq = 1;
    c.stamp = Nanos{0};
    d.command(c);
    for (int k = 0; k < 90; ++k) d.step(from_seconds(k / 30.0));
    const EyeDisplayStats s = d.stats();
    EXPECT_EQ(s.frames_rendered, 90u);
    EXPECT_EQ(s.video_frames, 90u);
    EXPECT_EQ(s.frames_dropped, 0u);
    EXPECT_EQ(s.blinks, 1u);
    EXPECT_TRUE(s.video_open);
  }  // the destructor finishes the file
  cv::VideoCapture cap(video);
  ASSERT_TRUE(cap.isOpened());
  std::vector<double> red;
  cv::Mat f;
  while (cap.read(f)) {
    ASSERT_EQ(f.cols, 320);
    ASSERT_EQ(f.rows, 180);
    red.push_back(redness(f, reference));
  }
  ASSERT_EQ(red.size(), 90u);
  // Frames 3–5 (0.1–0.2 s) are closed, 0–2 and 6–8 partial, 9–29 open: three blinks in 3 s.
  for (int blink = 0; blink < 3; ++blink) {
    const int k = 30 * blink;
    EXPECT_GT(red[k + 4], 50.0) << k;
    EXPECT_GT(red[k + 1], red[k + 15] + 10.0) << k;
    EXPECT_GT(red[k + 4], red[k + 1] + 10.0) << k;
    EXPECT_LT(red[k + 15], 25.0) << k;
  }
}

TEST(EyeDisplay, SavesAPngOnRequest) {
  TempDir dir;
  VirtualClock clock;
  EyeDisplay d(small_params(), clock);
  const std::string png = dir.path() + "/frame.png";
  d.request_png(png);
  d.step(Nanos{0});
  ASSERT_TRUE(std::filesystem::exists(png));
  const cv::Mat img = cv::imread(png);
  EXPECT_EQ(img.cols, 320);
  EXPECT_EQ(img.rows, 180);
  d.request_png(dir.path() + "/no/such/folder/frame.png");
  d.step(Nanos{1});
  EXPECT_EQ(d.stats().pngs_saved, 1u);
  EXPECT_EQ(d.stats().png_failures, 1u);
}

}  // namespace
}  // namespace eyecontact::output
