// A network camera that vanishes and comes back (issue 9): a real MJPEG-over-HTTP server (what
// IP cameras serve) on a local port, read by CameraCapture through OpenCV's FFmpeg backend.
// Stopping the server is the camera going away: the capture must notice, report the fault in
// its DeviceHealth, keep retrying without blocking for long, and deliver frames again once the
// server is back.

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "eyecontact/vision/camera_capture.hpp"
#include "test_support/log_capture.hpp"
#include "test_support/mjpeg_server.hpp"
#include "test_support/refused_connect.hpp"

namespace eyecontact::vision {
namespace {

using namespace std::chrono_literals;
using test_support::free_port;
using test_support::MjpegServer;

// Reads until a frame comes or `limit` passes; true with a frame.
bool frame_within(CameraCapture& cap, CapturedFrame& f, std::chrono::steady_clock::duration limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end)
    if (cap.read(f, 100ms)) return true;
  return false;
}

TEST(CameraStream, AVanishedNetworkCameraIsAFaultAndIsReconnected) {
  const unsigned short port = free_port();
  MjpegServer server(port);
  ASSERT_TRUE(server.start());
  SteadyClock clock;
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/stream.mjpg";
  ASSERT_EQ(capture_kind(url), CaptureKind::kStream);
  CameraCapture cap(CaptureOptions{url, 320, 240, 30.0, 0.5}, clock);
  CapturedFrame f;
  ASSERT_TRUE(frame_within(cap, f, 10s)) << "no frame from the stream";
  EXPECT_EQ(f.image.cols, 320);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(frame_within(cap, f, 2s));
  HealthSnapshot h = cap.health().snapshot();
  EXPECT_TRUE(h.up);
  EXPECT_EQ(h.downs, 0u);

  // The camera goes away.
  server.stop();
  const auto gone = std::chrono::steady_clock::now();
  while (cap.health().snapshot().up && std::chrono::steady_clock::now() - gone < 10s)
    (void)cap.read(f, 100ms);
  const double noticed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - gone).count();
  h = cap.health().snapshot();
  EXPECT_FALSE(h.up) << "the vanished camera was not noticed";
  EXPECT_EQ(h.downs, 1u);
  EXPECT_EQ(h.last, DeviceFault::kSilent);
  EXPECT_LT(noticed_s, 3.0);
  // While it is gone: retried, counted once, and a read never blocks for long.
  for (int i = 0; i < 10; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(cap.read(f, 100ms));
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2500ms);
  }
  EXPECT_GE(cap.stats().open_failures, 1u);
  EXPECT_EQ(cap.health().snapshot().downs, 1u) << "one fault however many retries";

  // Back: frames again within a few reconnect intervals.
  ASSERT_TRUE(server.start());
  const auto back = std::chrono::steady_clock::now();
  ASSERT_TRUE(frame_within(cap, f, 10s)) << "the camera came back but no frame arrived";
  const double recovered_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - back).count();
  EXPECT_TRUE(cap.health().snapshot().up);
  EXPECT_EQ(cap.stats().reconnects, 1u);
  EXPECT_LT(recovered_s, 3.0);
  std::cout << "network camera: gone noticed after " << noticed_s << " s, frames again "
            << recovered_s << " s after it came back\n";
}

// A reader slower than the stream (the HDTM's whole-frame search on a frame without a face takes
// longer than a frame period): the frames the socket queued meanwhile are passed over, so each
// read gives the newest, not the next of a backlog that grows by every frame it misses. Without
// that, a camera read at ~3 Hz for 3 s lags ~80 frames and a camera that goes away is noticed
// only when the backlog has drained.
TEST(CameraStream, ASlowReaderGetsTheNewestFrameNotABacklog) {
  const unsigned short port = free_port();
  MjpegServer server(port, MjpegServer::Numbered{});
  ASSERT_TRUE(server.start());
  SteadyClock clock;
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/stream.mjpg";
  CameraCapture cap(CaptureOptions{url, 320, 240, 30.0, 0.5}, clock);
  CapturedFrame f;
  ASSERT_TRUE(frame_within(cap, f, 10s)) << "no frame from the stream";
  int worst_lag = 0, fresh = 0;
  for (int i = 0; i < 10; ++i) {
    std::this_thread::sleep_for(300ms);  // processing the last frame
    ASSERT_TRUE(frame_within(cap, f, 2s));
    const int sent = static_cast<int>(server.sent() % 100);
    const int lag = (sent - MjpegServer::frame_number(f.image) + 100) % 100;
    worst_lag = std::max(worst_lag, lag);
    fresh += lag <= 4 ? 1 : 0;
  }
  // The frame read is a few behind the last one the server finished sending at most (measured
  // 1–2: frames in flight while read() returns and the lag is taken); a backlog would be ~9 more
  // at every read. A grab that was only slow because the machine was busy ends the drain early,
  // so two reads in ten may lag more under load.
  EXPECT_GE(fresh, 8) << "worst lag " << worst_lag;
  EXPECT_GE(cap.stats().skipped, 50u) << "~9 frames queue during each 300 ms";
  std::cout << "slow reader: worst lag " << worst_lag << " frames, " << cap.stats().skipped
            << " queued frames passed over\n";
  // The camera goes away: noticed at once, not after a backlog.
  std::this_thread::sleep_for(300ms);
  server.stop();
  const auto gone = std::chrono::steady_clock::now();
  while (cap.health().snapshot().up && std::chrono::steady_clock::now() - gone < 10s)
    (void)cap.read(f, 100ms);
  EXPECT_FALSE(cap.health().snapshot().up);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - gone).count(), 3.0);
}

using test_support::refuse_as_a_closed_port;
using test_support::refuse_as_the_ip_policy;

// OpenCV's FFmpeg backend says only that an open failed. Under systemd a camera whose address
// the unit does not allow is refused with EPERM (injected here at the check's connect): the
// warning then names the policy and what to run.
TEST(CameraStream, AStreamTheServicesIpPolicyRefusesIsNamedInTheWarning) {
  EXPECT_EQ(ip_policy_refusal("http://127.0.0.1:8080/v", 200ms, &refuse_as_the_ip_policy),
            "connect to 127.0.0.1:8080 (from http://127.0.0.1:8080/v): blocked by the service's IP "
            "policy (IPAddressAllow); run `eyecontact service-network` and install its drop-in "
            "(docs/operations.md, \"The network\")");
  EXPECT_EQ(ip_policy_refusal("rtsp://127.0.0.1/s", 200ms, &refuse_as_a_closed_port), "");
  EXPECT_EQ(ip_policy_refusal("udp://127.0.0.1:1234", 200ms, &refuse_as_the_ip_policy), "");
  EXPECT_EQ(ip_policy_refusal("/dev/video0", 200ms, &refuse_as_the_ip_policy), "");

  // Nothing listens on the port, so FFmpeg's open fails; the check's connect says EPERM.
  test_support::LogCapture log("camera");
  SteadyClock clock;
  const std::string url = "http://127.0.0.1:" + std::to_string(free_port()) + "/video.mjpg";
  CaptureOptions o{url, 320, 240, 30.0, 0.5};
  o.probe_connect = &refuse_as_the_ip_policy;
  CameraCapture cap(o, clock);
  EXPECT_FALSE(cap.connect());
  const auto warnings = log.at(spdlog::level::warn);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings.back().text.find("cannot open (attempt 1): connect to 127.0.0.1:"),
            std::string::npos)
      << warnings.back().text;
  EXPECT_NE(warnings.back().text.find("blocked by the service's IP policy (IPAddressAllow)"),
            std::string::npos)
      << warnings.back().text;
  // Without the policy the warning says what it always said.
  test_support::LogCapture plain_log("camera");
  CameraCapture plain(CaptureOptions{url, 320, 240, 30.0, 0.5}, clock);
  EXPECT_FALSE(plain.connect());
  const auto plain_warnings = plain_log.at(spdlog::level::warn);
  ASSERT_FALSE(plain_warnings.empty());
  EXPECT_EQ(plain_warnings.back().text.find("IP policy"), std::string::npos)
      << plain_warnings.back().text;
}

}  // namespace
}  // namespace eyecontact::vision
