#pragma once
// A network camera for tests: an MJPEG-over-HTTP server (multipart/x-mixed-replace, what IP
// cameras serve) on a local port, ~30 frames/s of one JPEG image to one client at a time.
// stop() is the camera going away (connection and port closed); start() brings it back.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace eyecontact::test_support {

// Serves multipart/x-mixed-replace JPEG frames at ~30 fps to every client, one at a time.
class MjpegServer {
 public:
  // Serves `frame` (default: a grey disc on blue, 320×240).
  explicit MjpegServer(unsigned short port, cv::Mat frame = {}) : port_(port) {
    if (frame.empty()) {
      frame = cv::Mat(240, 320, CV_8UC3, cv::Scalar(60, 90, 120));
      cv::circle(frame, {160, 120}, 50, cv::Scalar(200, 200, 200), -1);
    }
    cv::imencode(".jpg", frame, jpeg_);
  }
  ~MjpegServer() { stop(); }

  // A server whose frame k is flat grey at numbered_grey(k): a reader can tell which frame it got.
  struct Numbered {};
  MjpegServer(unsigned short port, Numbered) : MjpegServer(port) { numbered_ = true; }
  static int numbered_grey(std::uint64_t k) { return 30 + 2 * static_cast<int>(k % 100); }
  // The frame number (mod 100) of an image served by a numbered server.
  static int frame_number(const cv::Mat& image) {
    const double grey = cv::mean(image)[0];
    return static_cast<int>(std::lround((grey - 30.0) / 2.0));
  }
  // Frames whose last byte went into the socket.
  std::uint64_t sent() const { return sent_.load(); }

  // Binds and serves; false if the port cannot be bound.
  bool start() {
    // CLOEXEC: a daemon the test starts must not inherit the port (it would keep it open).
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port_);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listen_fd_, 4) != 0) {
      error_ = std::string("bind/listen: ") + std::strerror(errno);
      ::close(listen_fd_);
      listen_fd_ = -1;
      return false;
    }
    stop_ = false;
    thread_ = std::thread([this] { serve(); });
    return true;
  }
  // The camera goes away: the connection and the port close.
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (listen_fd_ >= 0) ::close(listen_fd_);
    listen_fd_ = -1;
  }
  int clients() const { return clients_.load(); }
  const std::string& error() const { return error_; }

 private:
  void serve() {
    while (!stop_) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (c < 0) continue;
      ++clients_;
      char req[2048];
      (void)::recv(c, req, sizeof req, 0);  // the GET; its content does not matter
      const std::string head =
          "HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=frame\r\n\r\n";
      bool ok = send_all(c, head.data(), head.size());
      while (ok && !stop_) {
        if (numbered_) {
          const cv::Mat flat(240, 320, CV_8UC3, cv::Scalar::all(numbered_grey(sent_.load())));
          cv::imencode(".jpg", flat, jpeg_);
        }
        const std::string part = "--frame\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                                 std::to_string(jpeg_.size()) + "\r\n\r\n";
        ok = send_all(c, part.data(), part.size()) &&
             send_all(c, reinterpret_cast<const char*>(jpeg_.data()), jpeg_.size()) &&
             send_all(c, "\r\n", 2);
        if (ok) ++sent_;
        std::this_thread::sleep_for(std::chrono::milliseconds(33));
      }
      ::close(c);
    }
  }
  static bool send_all(int fd, const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
      if (k <= 0) return false;
      p += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }

  unsigned short port_;
  std::vector<unsigned char> jpeg_;
  int listen_fd_ = -1;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::atomic<int> clients_{0};
  std::atomic<std::uint64_t> sent_{0};
  bool numbered_ = false;
  std::thread thread_;
};

// A free port below Linux's ephemeral range (32768–60999): a client that keeps reconnecting to
// a closed port in that range can end up connected to itself (TCP simultaneous open, the source
// port equal to the destination), and then the port is taken when the server comes back.
inline unsigned short free_port() {
  for (unsigned k = 0; k < 2000; ++k) {
    const auto port = static_cast<unsigned short>(20000 + (static_cast<unsigned>(::getpid()) * 7919u + k * 13u) % 12000u);
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    if (ok) return port;
  }
  return 0;
}

}  // namespace eyecontact::test_support
