// The media plugin (include/eyecontact/media/media.hpp): where it is found, what it refuses, and
// its images and videos read back by OpenCV linked directly.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "eyecontact/media/media.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::media {
namespace {

namespace fs = std::filesystem;

TEST(MediaPlugin, IsFoundInTheBuildTreeAndLoadedOnce) {
  std::string why;
  const Plugin* p = plugin(&why);
  ASSERT_NE(p, nullptr) << why;
  EXPECT_TRUE(loaded());
  EXPECT_EQ(p->abi, kAbi);
  EXPECT_EQ(plugin(), p);
  EXPECT_TRUE(fs::exists(loaded_path())) << loaded_path();
  EXPECT_EQ(fs::path(loaded_path()).filename(), "eyecontact-media.so");
}

TEST(MediaPlugin, SearchesTheEnvironmentAloneWhenItNamesAFile) {
  ::setenv("EYECONTACT_MEDIA_PLUGIN", "/nonexistent/eyecontact-media.so", 1);
  const auto places = search_path();
  ::unsetenv("EYECONTACT_MEDIA_PLUGIN");
  ASSERT_EQ(places.size(), 1u);
  EXPECT_EQ(places[0], "/nonexistent/eyecontact-media.so");
  const auto defaults = search_path();
  ASSERT_EQ(defaults.size(), 3u);  // beside the executable, the build tree, the install prefix
  EXPECT_NE(defaults[0].find("eyecontact/eyecontact-media.so"), std::string::npos);
}

TEST(MediaPlugin, RefusesAMissingFileAForeignLibraryAndAnotherAbi) {
  std::string why;
  EXPECT_EQ(load_from("/nonexistent/eyecontact-media.so", &why), nullptr);
  EXPECT_NE(why.find("/nonexistent/eyecontact-media.so"), std::string::npos) << why;

  test_support::TempDir dir;
  const std::string text = dir.path() + "/text.so";
  std::ofstream(text) << "not a shared object\n";
  EXPECT_EQ(load_from(text, &why), nullptr);
  EXPECT_NE(why.find(text), std::string::npos) << why;

  // OpenCV's core library: a real shared object without the entry point.
  Dl_info info{};
  ASSERT_NE(::dladdr(reinterpret_cast<void*>(&cv::getBuildInformation), &info), 0);
  EXPECT_EQ(load_from(info.dli_fname, &why), nullptr);
  EXPECT_NE(why.find("no entry point eyecontact_media_plugin"), std::string::npos) << why;

  EXPECT_EQ(load_from(EYECONTACT_WRONG_ABI_PLUGIN, &why), nullptr);
  EXPECT_NE(why.find("plugin ABI 2 (this program's: 1)"), std::string::npos) << why;
}

cv::Mat test_card(int shade) {
  cv::Mat m(120, 160, CV_8UC3, cv::Scalar(shade, 255 - shade, 60));
  cv::circle(m, {80, 60}, 30, cv::Scalar(255, 255, 255), cv::FILLED);
  return m;
}

TEST(MediaPlugin, WritesImagesOpenCvReadsBackAndReadsThem) {
  const Plugin* p = plugin();
  ASSERT_NE(p, nullptr);
  test_support::TempDir dir;
  const std::string png = dir.path() + "/card.png";
  const cv::Mat card = test_card(30);
  ASSERT_TRUE(p->write_image(png, card));
  const cv::Mat back = cv::imread(png);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, card, cv::NORM_INF), 0.0);  // PNG: lossless
  EXPECT_EQ(cv::norm(p->read_image(png), card, cv::NORM_INF), 0.0);
  EXPECT_TRUE(p->read_image(dir.path() + "/missing.png").empty());
  EXPECT_FALSE(p->write_image(dir.path() + "/no/such/folder.png", card));
  EXPECT_FALSE(p->write_image(dir.path() + "/card.unknown-extension", card));
}

TEST(MediaPlugin, RecordsAnMjpegVideoOpenCvPlaysBackAndPlaysIt) {
  const Plugin* p = plugin();
  ASSERT_NE(p, nullptr);
  test_support::TempDir dir;
  const std::string avi = dir.path() + "/cards.avi";
  {
    auto writer = p->open_mjpeg(avi, 30.0, 160, 120);
    ASSERT_NE(writer, nullptr);
    for (int i = 0; i < 5; ++i) writer->write(test_card(40 * i));
    writer->release();
  }
  cv::VideoCapture direct(avi, cv::CAP_OPENCV_MJPEG);
  ASSERT_TRUE(direct.isOpened());
  EXPECT_EQ(direct.get(cv::CAP_PROP_FRAME_COUNT), 5.0);

  auto reader = p->new_reader();
  ASSERT_TRUE(reader->open_file(avi, false)) << reader->last_error();
  EXPECT_TRUE(reader->is_open());
  EXPECT_EQ(reader->width_px(), 160);
  EXPECT_EQ(reader->height_px(), 120);
  EXPECT_NEAR(reader->fps(), 30.0, 1e-6);
  int frames = 0;
  cv::Mat frame;
  while (reader->grab() && reader->retrieve(frame)) {
    // MJPEG is lossy: each frame is near its card, and far from the others.
    EXPECT_LT(cv::norm(frame, test_card(40 * frames), cv::NORM_L1) / static_cast<double>(frame.total()), 12.0);
    ++frames;
  }
  EXPECT_EQ(frames, 5);
  reader->release();
  EXPECT_FALSE(reader->is_open());
  EXPECT_FALSE(reader->open_file(dir.path() + "/missing.avi", false));
  EXPECT_NE(reader->last_error().find("missing.avi: No such file"), std::string::npos)
      << reader->last_error();
  EXPECT_EQ(p->open_mjpeg(dir.path() + "/no/such/folder.avi", 30.0, 160, 120), nullptr);
}

}  // namespace
}  // namespace eyecontact::media
