#include "eyecontact/vision/camera_capture.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <unistd.h>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/service_network.hpp"
#include "eyecontact/media/media.hpp"

namespace eyecontact::vision {

namespace {
constexpr std::chrono::milliseconds kStreamTimeout{2000};
}  // namespace

CaptureKind capture_kind(const std::string& device) {
  if (!device.empty() && device.find_first_not_of("0123456789") == std::string::npos)
    return CaptureKind::kDevice;
  if (device.rfind("/dev/", 0) == 0) return CaptureKind::kDevice;
  for (const char* scheme : {"http://", "https://", "rtsp://", "tcp://", "udp://"})
    if (device.rfind(scheme, 0) == 0) return CaptureKind::kStream;
  if (device.find('%') != std::string::npos) return CaptureKind::kSequence;
  return CaptureKind::kFile;
}

std::string ip_policy_refusal(const std::string& url, std::chrono::milliseconds timeout,
                              ConnectFn connect) {
  if (url.rfind("udp://", 0) == 0) return {};
  const auto e = stream_endpoint("camera", url);
  if (!e || e->host.empty()) return {};
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(e->host.c_str(), std::to_string(e->port).c_str(), &hints, &found) != 0)
    return {};
  std::string refusal;
  for (const addrinfo* a = found; a != nullptr && refusal.empty(); a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) continue;
    int err = (connect ? connect : &::connect)(fd, a->ai_addr, a->ai_addrlen) == 0 ? 0 : errno;
    if (err == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      err = ::poll(&p, 1, static_cast<int>(timeout.count())) == 1 ? 0 : ETIMEDOUT;
      socklen_t len = sizeof err;
      if (err == 0) ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    }
    ::close(fd);
    if (err == EPERM)
      refusal = blocked_by_ip_policy(fmt::format("connect to {}:{} (from {})", e->host, e->port,
                                                 url));
  }
  ::freeaddrinfo(found);
  return refusal;
}

CameraCapture::CameraCapture(CaptureOptions options, Clock& clock)
    : options_(std::move(options)), clock_(clock), kind_(capture_kind(options_.device)) {}

CameraCapture::~CameraCapture() = default;

bool CameraCapture::open() {
  const auto log = logging::get("camera");
  std::string why;
  if (!cap_) {
    if (const media::Plugin* p = media::plugin(&why)) cap_ = p->new_reader();
  }
  bool ok = false;
  if (cap_) {
    if (kind_ == CaptureKind::kDevice) {
      ok = cap_->open_device(options_.device, options_.width_px, options_.height_px,
                             options_.fps);
    } else if (kind_ == CaptureKind::kStream) {
      // A camera that vanished must not block the thread for FFmpeg's default 30 s.
      ok = cap_->open_stream(options_.device, static_cast<int>(kStreamTimeout.count()));
    } else {
      ok = cap_->open_file(options_.device, kind_ == CaptureKind::kSequence);
    }
    why = cap_->last_error();
  } else {
    why = "no video input (OpenCV's media plugin): " + why;
  }
  if (!ok) {
    ++stats_.open_failures;
    health_.down(DeviceFault::kOpenFailed);
    if (stats_.open_failures == 1 || stats_.open_failures % 60 == 0) {
      // FFmpeg tells no reason; the one this shell can find out is the service's IP policy.
      const std::string refusal =
          kind_ == CaptureKind::kStream
              ? ip_policy_refusal(options_.device, std::chrono::milliseconds(500),
                                  options_.probe_connect)
              : std::string();
      if (refusal.empty() && !why.empty()) why = ": " + why;
      log->warn("camera {}: cannot open (attempt {}){}, retrying every {:.1f} s",
                options_.device, stats_.open_failures,
                refusal.empty() ? why : ": " + refusal, options_.reconnect_interval_s);
    }
    return false;
  }
  if (ever_opened_) {
    ++stats_.reconnects;
    log->info("camera {}: reconnected", options_.device);
  } else {
    log->info("camera {}: open, {}x{} at {:.1f} fps", options_.device, cap_->width_px(),
              cap_->height_px(), cap_->fps());
  }
  ever_opened_ = true;
  stats_.connected = true;
  paced_ = false;
  return true;
}

bool CameraCapture::connect() {
  if (stats_.connected) return true;
  if (finished_) return false;
  if (open()) return true;
  next_open_ = clock_.now() + from_seconds(options_.reconnect_interval_s);
  return false;
}

bool CameraCapture::grab_newest() {
  if (!live()) return cap_->grab();
  // A live source read more slowly than it delivers (the HDTM's whole-frame search takes longer
  // than a frame period) queues frames: a network stream in the socket without bound, a V4L2
  // device in its few driver buffers. Each would be older than the last. A grab that returns
  // within a quarter of a period took a frame that was waiting; grab again until one has to wait
  // for the source (that one is new), at most kMaxSkipped times.
  const Nanos quick = from_seconds(0.25 / options_.fps);
  for (int i = 0;; ++i) {
    const Nanos t0 = clock_.now();
    if (!cap_->grab()) return false;
    if (clock_.now() - t0 >= quick || i == kMaxSkipped) return true;
    ++stats_.skipped;  // this one was waiting: the next may be newer
  }
}

bool CameraCapture::read(CapturedFrame& out, std::chrono::milliseconds timeout) {
  const Nanos deadline = clock_.now() + timeout;
  if (finished_) {
    clock_.sleep_until(deadline);
    return false;
  }
  if (!stats_.connected) {
    if (clock_.now() < next_open_) {
      clock_.sleep_until(std::min(deadline, next_open_));
      return false;
    }
    if (!open()) {
      next_open_ = clock_.now() + from_seconds(options_.reconnect_interval_s);
      clock_.sleep_until(std::min(deadline, next_open_));
      return false;
    }
  }
  if (!live()) {
    if (!paced_) {
      file_start_ = clock_.now();
      paced_ = true;
    }
    // Pace playback: frame n is due at start + n / fps.
    const Nanos due = file_start_ + from_seconds(static_cast<double>(stats_.frames) / options_.fps);
    if (due > deadline) {
      clock_.sleep_until(deadline);
      return false;
    }
    clock_.sleep_until(due);
  }
  bool ok = grab_newest();
  out.stamp = clock_.now();
  if (ok) ok = cap_->retrieve(out.image);
  if (!ok) {
    if (!live()) {
      finished_ = true;  // end of the file or sequence
      logging::get("camera")->info("camera {}: end after {} frames", options_.device,
                                   stats_.frames);
      return false;
    }
    ++stats_.read_failures;
    stats_.connected = false;
    cap_->release();
    health_.down(::access(options_.device.c_str(), F_OK) == 0 || options_.device.rfind("/dev/", 0) != 0
                     ? DeviceFault::kSilent
                     : DeviceFault::kUnplugged);
    logging::get("camera")->warn("camera {}: no frame; reconnecting", options_.device);
    next_open_ = clock_.now() + from_seconds(options_.reconnect_interval_s);
    return false;
  }
  if (last_stamp_.count() >= 0) {
    const double dt = to_seconds(out.stamp - last_stamp_);
    if (live() && dt > 1.5 / options_.fps)
      stats_.dropped += static_cast<std::uint64_t>(std::max(0.0, std::round(dt * options_.fps) - 1.0));
    if (dt > 0.0) {
      period_ema_s_ = period_ema_s_ > 0.0 ? period_ema_s_ + 0.1 * (dt - period_ema_s_) : dt;
      stats_.fps = 1.0 / period_ema_s_;
    }
  }
  last_stamp_ = out.stamp;
  out.seq = stats_.frames++;
  health_.up();
  return true;
}

}  // namespace eyecontact::vision
