#include "eyecontact/output/eye_display.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/media/media.hpp"

namespace eyecontact::output {

namespace {

// Splits "[host]:N[.S]" into host and display number; false when malformed.
bool parse_display(const std::string& d, std::string& host, int& number) {
  const auto colon = d.rfind(':');
  if (colon == std::string::npos || colon + 1 >= d.size()) return false;
  host = d.substr(0, colon);
  const std::string rest = d.substr(colon + 1);
  const std::string num = rest.substr(0, rest.find('.'));
  if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos) return false;
  number = std::atoi(num.c_str());
  return true;
}

bool connect_unix(const std::string& path, std::string* why) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (why) *why = std::strerror(errno);
    return false;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  const bool ok = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  if (!ok && why) *why = fmt::format("{}: {}", path, std::strerror(errno));
  ::close(fd);
  return ok;
}

bool connect_tcp(const std::string& host, int port, std::string* why) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port);
  if (const int e = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &res); e != 0) {
    if (why) *why = fmt::format("{}: {}", host, ::gai_strerror(e));
    return false;
  }
  bool ok = false;
  for (addrinfo* a = res; a && !ok; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      ok = true;
    } else if (errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      int err = 0;
      socklen_t len = sizeof(err);
      ok = ::poll(&p, 1, 500) == 1 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 &&
           err == 0;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  if (!ok && why) *why = fmt::format("{}:{}: no X server answers", host, port);
  return ok;
}

}  // namespace

bool EyeDisplay::display_available(const std::string& display, std::string* why) {
  if (display.empty() || display == "none") {
    if (why) *why = "no display configured";
    return false;
  }
  std::string host;
  int number = 0;
  if (!parse_display(display, host, number)) {
    if (why) *why = fmt::format("'{}' is not an X display name", display);
    return false;
  }
  if (host.empty() || host == "unix")
    return connect_unix(fmt::format("/tmp/.X11-unix/X{}", number), why);
  return connect_tcp(host, 6000 + number, why);
}

EyeDisplay::EyeDisplay(EyeDisplayParams params, Clock& clock)
    : params_(std::move(params)),
      clock_(clock),
      renderer_(params_.renderer),
      animator_(params_.blink) {
  if (!(params_.fps > 0.0)) throw std::invalid_argument("EyeDisplay: fps must be > 0");
  frame_.create(params_.renderer.height_px, params_.renderer.width_px, CV_8UC3);
  frame_.setTo(params_.renderer.background);
}

EyeDisplay::~EyeDisplay() {
  stop();
  close_video();
}

void EyeDisplay::start() {
  if (thread_.joinable()) return;
  auto log = logging::get("eyes");
  std::string why;
  use_window_ = display_available(params_.display, &why);
  // The plugin loads here, at start-up, not in the render thread's first slot.
  if ((use_window_ || !params_.video_path.empty()) && media::plugin(&why) == nullptr) {
    log->warn("eyes: no window and no video without the media plugin ({})", why);
    use_window_ = false;
  }
  if (use_window_) {
    // Qt (OpenCV's highgui here) reads DISPLAY when the first window is made, on our thread.
    ::setenv("DISPLAY", params_.display.c_str(), 1);
  } else if (params_.display != "none") {
    log->warn("eyes: display {} is not available ({}); running headless", params_.display, why);
  }
  open_video();
  stop_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] { run(); });
  log->info("eyes: {}×{} at {} Hz, window {}, video {}", params_.renderer.width_px,
            params_.renderer.height_px, params_.fps, use_window_ ? params_.display : "none",
            video_ ? params_.video_path : std::string("off"));
}

void EyeDisplay::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  thread_.join();
  close_video();
}

void EyeDisplay::request_png(const std::string& path) {
  media::plugin();  // loaded here (never the tick's thread), not by the render thread
  std::lock_guard lock(png_mutex_);
  png_request_ = path;
}

EyeDisplayStats EyeDisplay::stats() const {
  EyeDisplayStats s;
  s.frames_rendered = frames_rendered_.load(std::memory_order_relaxed);
  s.frames_dropped = frames_dropped_.load(std::memory_order_relaxed);
  s.video_frames = video_frames_.load(std::memory_order_relaxed);
  s.frames_shown = frames_shown_.load(std::memory_order_relaxed);
  s.commands = commands_.load(std::memory_order_relaxed);
  s.commands_overwritten = box_.overwritten();
  s.blinks = blinks_.load(std::memory_order_relaxed);
  s.pngs_saved = pngs_saved_.load(std::memory_order_relaxed);
  s.png_failures = png_failures_.load(std::memory_order_relaxed);
  s.window_open = window_flag_.load(std::memory_order_relaxed);
  s.video_open = video_flag_.load(std::memory_order_relaxed);
  s.blinking = blinking_flag_.load(std::memory_order_relaxed);
  s.last_render_ms = static_cast<double>(last_render_ns_.load(std::memory_order_relaxed)) * 1e-6;
  s.max_render_ms = static_cast<double>(max_render_ns_.load(std::memory_order_relaxed)) * 1e-6;
  s.first_frame = Nanos{first_frame_ns_.load(std::memory_order_relaxed)};
  return s;
}

const cv::Mat& EyeDisplay::step(Nanos now) {
  open_video();
  render_slot(now);
  if (window_) show_window();
  return frame_;
}

void EyeDisplay::render_slot(Nanos slot) {
  if (!have_first_) {
    have_first_ = true;
    first_frame_ns_.store(slot.count(), std::memory_order_relaxed);
  }
  EyeCommand c;
  if (box_.take(c)) {
    animator_.apply(c);
    commands_.fetch_add(1, std::memory_order_relaxed);
  }
  const EyePose pose = animator_.pose_at(slot);
  if (params_.shown != nullptr) params_.shown->publish(EyesShown{slot, pose.closure});
  blinks_.store(animator_.blinks_started(), std::memory_order_relaxed);
  blinking_flag_.store(animator_.blinking(), std::memory_order_relaxed);

  // Render cost is CPU time, not session time: measured on the steady clock even in simulation.
  static const SteadyClock cost_clock;
  const Nanos t0 = cost_clock.now();
  renderer_.render(pose, frame_);
  const std::int64_t cost = (cost_clock.now() - t0).count();
  last_render_ns_.store(cost, std::memory_order_relaxed);
  if (cost > max_render_ns_.load(std::memory_order_relaxed))
    max_render_ns_.store(cost, std::memory_order_relaxed);
  frames_rendered_.fetch_add(1, std::memory_order_relaxed);

  if (video_) {
    video_->write(frame_);
    video_frames_.fetch_add(1, std::memory_order_relaxed);
  }
  std::string png;
  {
    std::unique_lock lock(png_mutex_, std::try_to_lock);
    if (lock.owns_lock() && !png_request_.empty()) png.swap(png_request_);
  }
  if (!png.empty()) {
    const media::Plugin* media = media::plugin();
    const bool ok = media != nullptr && media->write_image(png, frame_);
    (ok ? pngs_saved_ : png_failures_).fetch_add(1, std::memory_order_relaxed);
    if (!ok) logging::get("eyes")->warn("eyes: cannot write {}", png);
  }
}

void EyeDisplay::run() {
  auto log = logging::get("eyes");
  if (use_window_) open_window();
  const Nanos period = from_seconds(1.0 / params_.fps);
  Nanos slot = clock_.now();
  do {  // at least one frame, so that even a short run leaves a playable video
    render_slot(slot);
    if (window_) show_window();
    slot += period;
    const Nanos now = clock_.now();
    if (now >= slot + period) {
      // Late by whole periods: skip them (counted) instead of bursting to catch up. The video
      // repeats the last frame for each skipped slot so its timeline stays the session's
      // (at most one second of repeats per stall).
      const std::int64_t missed = (now - slot).count() / period.count();
      frames_dropped_.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
      if (video_) {
        const std::int64_t repeats = std::min<std::int64_t>(
            missed, static_cast<std::int64_t>(std::ceil(params_.fps)));
        for (std::int64_t i = 0; i < repeats; ++i) video_->write(frame_);
        video_frames_.fetch_add(static_cast<std::uint64_t>(repeats), std::memory_order_relaxed);
      }
      slot += period * missed;
      log->debug("eyes: {} frame slots dropped", missed);
    }
    clock_.sleep_until(slot);
  } while (!stop_.load(std::memory_order_acquire));
  close_window();
}

void EyeDisplay::open_window() {
  const media::Plugin* media = media::plugin();
  try {
    // At the projector's resolution, borderless, full screen (media::Plugin::open_window).
    if (media != nullptr)
      window_ = media->open_window(params_.window_name, params_.renderer.width_px,
                                   params_.renderer.height_px);
  } catch (const std::exception& e) {
    logging::get("eyes")->warn("eyes: cannot open the eye window: {}", e.what());
    window_.reset();
  }
  window_flag_.store(window_ != nullptr, std::memory_order_relaxed);
}

void EyeDisplay::show_window() {
  try {
    window_->show(frame_);
    frames_shown_.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {
    logging::get("eyes")->warn("eyes: the eye window failed ({}); running headless", e.what());
    close_window();
  }
}

void EyeDisplay::close_window() {
  window_.reset();  // destroys the window
  window_flag_.store(false, std::memory_order_relaxed);
}

void EyeDisplay::open_video() {
  if (params_.video_path.empty() || video_tried_) return;
  video_tried_ = true;  // one file per EyeDisplay: never reopened (that would truncate it)
  // OpenCV's own MJPEG/AVI writer: no FFmpeg or GStreamer plugin needed, works headless.
  const media::Plugin* media = media::plugin();
  auto writer = media != nullptr ? media->open_mjpeg(params_.video_path, params_.fps,
                                                      params_.renderer.width_px,
                                                      params_.renderer.height_px)
                                 : nullptr;
  if (!writer) {
    logging::get("eyes")->warn("eyes: cannot record {}; no video", params_.video_path);
    return;
  }
  video_ = std::move(writer);
  video_flag_.store(true, std::memory_order_relaxed);
}

void EyeDisplay::close_video() {
  if (!video_) return;
  video_->release();
  video_.reset();
  video_flag_.store(false, std::memory_order_relaxed);
}

}  // namespace eyecontact::output
