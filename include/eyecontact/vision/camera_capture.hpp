#pragma once
// Camera capture on OpenCV's videoio (through the media plugin, include/eyecontact/media/media.hpp,
// loaded by the first open): a V4L2 device (/dev/videoN or an index), a network camera's
// stream (an IP camera's MJPEG over HTTP, RTSP; through FFmpeg, with open/read timeouts), a video file, or
// an image sequence (a printf pattern such as frames/%04d.png). Frames are stamped with the
// Clock when grab() returns. Live devices: frames missing by their stamps (a gap of more than
// 1.5 periods) are counted as dropped; frames a live source queued while the previous one was
// being processed are passed over, so read() gives the newest (a stream read at 5 Hz lags by at
// most a frame, not by all the frames since it started); a device that stops delivering is
// closed and reopened every reconnect_interval_s. Files and sequences are paced at the configured fps on the clock (so
// the daemon sees camera-like timing; a VirtualClock makes that instantaneous) and end once.
// Threading: one thread (the camera-capture thread) calls everything.

#include <sys/socket.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/device_health.hpp"

namespace eyecontact::media {
class VideoReader;
}

namespace eyecontact::vision {

// How the IP-policy check of a stream starts its connect: ::connect, or a test's function that
// fails with a chosen errno.
using ConnectFn = int (*)(int fd, const sockaddr* address, socklen_t length);

struct CaptureOptions {
  std::string device;
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  double reconnect_interval_s = 1.0;
  ConnectFn probe_connect = nullptr;  // ip_policy_refusal's connect (null: ::connect)
};

// Whether the service's IP policy is why a network stream cannot be opened. OpenCV's FFmpeg
// backend says only that an open failed, so after a failed open of a TCP-borne stream (http,
// https, rtsp, tcp) CameraCapture tries a plain TCP connect to the URL's host and port (at most
// `timeout`, then closed): an EPERM — the kernel's answer under systemd's IPAddressDeny= — gives
// blocked_by_ip_policy's words (core/service_network.hpp) for the warning. Empty for any other
// outcome, which leaves the reason as unknown as FFmpeg left it, and for udp:// streams, whose
// refusal (a dropped datagram) no connect can see.
std::string ip_policy_refusal(const std::string& url, std::chrono::milliseconds timeout,
                              ConnectFn connect = nullptr);

struct CapturedFrame {
  cv::Mat image;  // BGR; reused by the next read() unless cloned
  Nanos stamp{0};
  std::uint64_t seq = 0;
};

struct CaptureStats {
  std::uint64_t frames = 0;          // frames delivered
  std::uint64_t dropped = 0;         // frames missing by their stamps (live devices)
  std::uint64_t skipped = 0;         // queued frames passed over for a newer one (live sources)
  std::uint64_t read_failures = 0;   // grab/retrieve failures
  std::uint64_t reconnects = 0;      // successful reopenings after a loss
  std::uint64_t open_failures = 0;
  double fps = 0.0;                  // measured, smoothed
  bool connected = false;
};

enum class CaptureKind { kDevice, kStream, kFile, kSequence };
// What a device string names: a digit string or /dev/… is a device, a URL (http://, https://,
// rtsp://, tcp://, udp://) a network camera's stream, a '%' pattern a sequence, anything else a
// video file. Devices and streams are live: they are not paced, never "end", and are reopened
// when they stop delivering.
CaptureKind capture_kind(const std::string& device);

class CameraCapture {
 public:
  CameraCapture(CaptureOptions options, Clock& clock);
  ~CameraCapture();
  CameraCapture(const CameraCapture&) = delete;
  CameraCapture& operator=(const CameraCapture&) = delete;

  // The next frame, or false when none came within `timeout` (device missing or reconnecting, or
  // a file that has ended: see finished()).
  bool read(CapturedFrame& out, std::chrono::milliseconds timeout);
  // Opens the device now (read() does so lazily), for a start-up check; true when it is open.
  // A failure is counted in open_failures and the next read() retries after the interval.
  // Playback of a file or sequence is paced from the first read(), not from here.
  bool connect();
  bool finished() const { return finished_; }
  const CaptureStats& stats() const { return stats_; }
  CaptureKind kind() const { return kind_; }
  // Up from a delivered frame; down when the device cannot be opened (open_failed) or stops
  // delivering (unplugged when its node is gone, else silent). A file or sequence that has
  // ended is not a fault.
  const DeviceHealth& health() const { return health_; }

 private:
  bool open();
  // grab() of the newest frame a live source has: queued ones are passed over (see .cpp).
  bool grab_newest();
  static constexpr int kMaxSkipped = 64;
  bool live() const { return kind_ == CaptureKind::kDevice || kind_ == CaptureKind::kStream; }

  CaptureOptions options_;
  Clock& clock_;
  CaptureKind kind_;
  std::unique_ptr<media::VideoReader> cap_;  // made by the first open()
  CaptureStats stats_;
  DeviceHealth health_;
  bool finished_ = false;
  bool ever_opened_ = false;
  Nanos next_open_{0};
  Nanos last_stamp_{-1};
  Nanos file_start_{0};
  bool paced_ = false;  // file_start_ set by the first read() after opening
  double period_ema_s_ = 0.0;
};

}  // namespace eyecontact::vision
