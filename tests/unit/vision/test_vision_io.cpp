// The shells: capture from an image sequence on a virtual clock (pacing, stamps, end), a camera
// that is not there (no throw, retried), the camera head source end to end, and the UDP input on
// loopback.
#include <gtest/gtest.h>

#include <cmath>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/camera_sources.hpp"
#include "eyecontact/vision/udp_head_source.hpp"
#include "photos.hpp"
#include "test_support/log_capture.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::vision {
namespace {

using namespace std::chrono_literals;

TEST(CaptureKind, NamesWhatADeviceStringIs) {
  EXPECT_EQ(capture_kind("0"), CaptureKind::kDevice);
  EXPECT_EQ(capture_kind("/dev/video2"), CaptureKind::kDevice);
  EXPECT_EQ(capture_kind("frames/%04d.png"), CaptureKind::kSequence);
  EXPECT_EQ(capture_kind("session.avi"), CaptureKind::kFile);
}

void write_sequence(const std::string& dir, int n) {
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat portrait;
  cv::resize(photos::load(photos::kGraceHopper), portrait, cv::Size(256, 300));
  portrait.copyTo(frame(cv::Rect(200, 90, 256, 300)));
  for (int i = 0; i < n; ++i) cv::imwrite(fmt::format("{}/f{:03d}.png", dir, i), frame);
}

TEST(CameraCapture, PlaysAnImageSequenceAtTheConfiguredRate) {
  test_support::TempDir dir;
  write_sequence(dir.path(), 4);
  VirtualClock clock;
  CameraCapture cap(CaptureOptions{dir.path() + "/f%03d.png", 640, 480, 25.0, 1.0}, clock);
  CapturedFrame f;
  std::vector<Nanos> stamps;
  while (cap.read(f, 1000ms)) stamps.push_back(f.stamp);
  ASSERT_EQ(stamps.size(), 4u);
  EXPECT_TRUE(cap.finished());
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_EQ(stamps[i] - stamps[i - 1], 40ms);
  EXPECT_EQ(cap.stats().frames, 4u);
  EXPECT_EQ(cap.stats().dropped, 0u);
  EXPECT_NEAR(cap.stats().fps, 25.0, 1e-6);
  EXPECT_EQ(f.image.cols, 640);
}

TEST(CameraCapture, AMissingCameraIsRetriedNotFatal) {
  VirtualClock clock;
  CameraCapture cap(CaptureOptions{"/dev/video-eyecontact-none", 640, 480, 30.0, 0.5}, clock);
  CapturedFrame f;
  EXPECT_FALSE(cap.read(f, 200ms));
  EXPECT_EQ(cap.stats().open_failures, 1u);
  EXPECT_FALSE(cap.read(f, 200ms));  // still inside the reconnect interval: no new attempt
  EXPECT_EQ(cap.stats().open_failures, 1u);
  EXPECT_FALSE(cap.read(f, 200ms));  // t = 0.4 s
  EXPECT_EQ(cap.stats().open_failures, 1u);
  EXPECT_FALSE(cap.read(f, 200ms));  // t = 0.6 s: the second attempt
  EXPECT_EQ(cap.stats().open_failures, 2u);
  EXPECT_FALSE(cap.stats().connected);
  EXPECT_FALSE(cap.finished());
}

TEST(CameraHeadSource, TracksTheHeadOfARecordedSequence) {
  test_support::TempDir dir;
  write_sequence(dir.path(), 3);
  Config c;
  c.vision.camera.device = dir.path() + "/f%03d.png";
  VirtualClock clock;
  CameraHeadSource source(c, clock);
  HeadObservation o;
  int visible = 0;
  while (source.read(o, 1000ms)) visible += o.visible ? 1 : 0;
  EXPECT_EQ(visible, 3);
  EXPECT_TRUE(source.finished());
  EXPECT_FALSE(source.last().searched);  // the last frames were tracked in a region
  // The person is in front of the camera (along its heading in the room frame).
  const Pose2& cam = c.frames.camera;
  EXPECT_GT((o.x_m - cam.x_m) * std::cos(cam.yaw_rad) + (o.y_m - cam.y_m) * std::sin(cam.yaw_rad),
            0.3);
}

int udp_sender() { return ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0); }

void send_to(int fd, int port, const std::string& text) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::sendto(fd, text.data(), text.size(), 0, reinterpret_cast<const sockaddr*>(&a),
                     sizeof a),
            static_cast<ssize_t>(text.size()));
}

TEST(UdpHeadSource, AcceptsValidDatagramsAndCountsTheRest) {
  Config c;
  c.vision.udp.port = 0;  // any free port
  VirtualClock clock(Nanos{5'000'000'000});
  UdpHeadSource source(c, clock);
  ASSERT_GT(source.port(), 0);
  const int fd = udp_sender();
  ASSERT_GE(fd, 0);
  HeadObservation o;
  EXPECT_FALSE(source.read(o, 20ms));  // nothing sent yet
  send_to(fd, source.port(), "ECHEAD 1 1 room 1 0.4 0.1 1.1 12 -4 2 0.7\n");
  ASSERT_TRUE(source.read(o, 1000ms));
  EXPECT_TRUE(o.visible);
  EXPECT_EQ(o.stamp, Nanos{5'000'000'000});
  EXPECT_NEAR(rad_to_deg(o.yaw_rad), 12.0, 1e-9);
  send_to(fd, source.port(), "ECHEAD 1 2 room 1 0.4 0.1 1.1 999 -4 2 0.7\n");  // out of range
  send_to(fd, source.port(), std::string(600, 'x'));                           // too long
  send_to(fd, source.port(), "ECHEAD 1 1 room 1 0.4 0.1 1.1 12 -4 2 0.7\n");   // old seq
  send_to(fd, source.port(), "ECHEAD 1 3 room 0 0 0 0 0 0 0 0\n");
  ASSERT_TRUE(source.read(o, 1000ms));
  EXPECT_FALSE(o.visible);
  EXPECT_EQ(source.stats().malformed, 2u);
  EXPECT_EQ(source.stats().by_error[static_cast<std::size_t>(DatagramError::kTooLong)], 1u);
  EXPECT_EQ(source.stats().out_of_order, 1u);
  EXPECT_EQ(source.stats().accepted, 2u);
  ::close(fd);
}

TEST(UdpHeadSource, DatagramsFromOutsideAllowFromAreDroppedWithAWarningNamingTheKey) {
  // The trackers allowed are on other PCs: this machine's loopback is not among them.
  test_support::LogCapture log("head");
  Config c;
  c.vision.udp.port = 0;
  c.vision.udp.allow_from = "10.0.0.7, 192.168.2.0/24";
  VirtualClock clock(Nanos{5'000'000'000});
  UdpHeadSource source(c, clock);
  const int fd = udp_sender();
  ASSERT_GE(fd, 0);
  send_to(fd, source.port(), "ECHEAD 1 1 room 1 0.4 0.1 1.1 12 -4 2 0.7\n");
  HeadObservation o;
  for (int i = 0; i < 50 && source.refused() == 0; ++i) EXPECT_FALSE(source.read(o, 20ms));
  EXPECT_EQ(source.refused(), 1u);
  EXPECT_EQ(source.stats().accepted, 0u);
  const auto warnings = log.at(spdlog::level::warn);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].text,
            "udp head datagram from 127.0.0.1 dropped: not in vision.udp.allow_from (10.0.0.7, "
            "192.168.2.0/24); 1 so far");
  // A prefix that holds the sender lets it in.
  c.vision.udp.allow_from = "10.0.0.7, 127.0.0.0/8";
  UdpHeadSource open_source(c, clock);
  send_to(fd, open_source.port(), "ECHEAD 1 1 room 1 0.4 0.1 1.1 12 -4 2 0.7\n");
  ASSERT_TRUE(open_source.read(o, 1000ms));
  EXPECT_EQ(open_source.refused(), 0u);
  ::close(fd);
}

TEST(UdpHeadSource, ABusyPortIsAClearError) {
  Config c;
  c.vision.udp.port = 0;
  VirtualClock clock;
  UdpHeadSource first(c, clock);
  c.vision.udp.port = first.port();
  try {
    UdpHeadSource second(c, clock);
    FAIL() << "bound the same port twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vision.udp"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eyecontact::vision
