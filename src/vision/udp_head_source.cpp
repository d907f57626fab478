#include "eyecontact/vision/udp_head_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/vision/head_tracker.hpp"

namespace eyecontact::vision {

UdpHeadSource::UdpHeadSource(const Config& config, Clock& clock)
    : clock_(clock), receiver_(camera_pose_in_room(config)),
      allow_from_text_(config.vision.udp.allow_from) {
  const std::string where = fmt::format("{}:{}", config.vision.udp.bind, config.vision.udp.port);
  const auto allowed = parse_ipv4_prefixes(config.vision.udp.allow_from);
  if (!allowed)
    throw std::runtime_error(fmt::format("vision.udp.allow_from: '{}': {}",
                                         config.vision.udp.allow_from,
                                         check_ipv4_prefixes(config.vision.udp.allow_from)));
  allow_from_ = *allowed;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(config.vision.udp.port));
  if (inet_pton(AF_INET, config.vision.udp.bind.c_str(), &addr.sin_addr) != 1)
    throw std::runtime_error(fmt::format("vision.udp.bind: '{}' is not an IPv4 address",
                                         config.vision.udp.bind));
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw std::runtime_error(fmt::format("udp {}: socket: {}", where, std::strerror(errno)));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(fmt::format("vision.udp: cannot listen on {}: {}", where,
                                         std::strerror(e)));
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  logging::get("head")->info("head poses from UDP {}:{}, sent from {} (vision.udp.allow_from)",
                             config.vision.udp.bind, port_, allow_from_text_);
}

UdpHeadSource::~UdpHeadSource() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpHeadSource::read(HeadObservation& out, std::chrono::milliseconds timeout) {
  std::array<char, kMaxHeadDatagram + 1> buf{};
  int wait_ms = static_cast<int>(timeout.count());
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) return false;
    if (r <= 0) return false;
    wait_ms = 0;  // drain what is there, then report a timeout
    // MSG_TRUNC: the datagram's real length, so an oversized one is rejected, not cut.
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
      return false;
    }
    const std::uint32_t source = ntohl(from.sin_addr.s_addr);
    if (std::none_of(allow_from_.begin(), allow_from_.end(),
                     [source](const Ipv4Prefix& a) { return a.contains(source); })) {
      ++refused_;
      if (refused_ == 1 || refused_ % 1000 == 0)
        logging::get("head")->warn(
            "udp head datagram from {} dropped: not in vision.udp.allow_from ({}); {} so far",
            Ipv4Prefix{source, 32}.text(), allow_from_text_, refused_);
      continue;
    }
    const std::size_t len = static_cast<std::size_t>(n);
    const std::span<const char> bytes(buf.data(), std::min(len, buf.size()));
    // A truncated datagram is reported as too long: give the parser the length it had.
    std::array<char, kMaxHeadDatagram + 1> too_long{};
    const std::span<const char> view =
        len > buf.size() ? std::span<const char>(too_long.data(), too_long.size()) : bytes;
    if (receiver_.on_datagram(view, clock_.now(), out)) return true;
    const auto& s = receiver_.stats();
    const std::uint64_t bad = s.malformed + s.out_of_order;
    if (bad == 1 || bad % 1000 == 0)
      logging::get("head")->warn("udp head datagram dropped ({}); {} malformed, {} out of order",
                                 receiver_.last_error() == DatagramError::kNone
                                     ? std::string_view("out of order")
                                     : to_string(receiver_.last_error()),
                                 s.malformed, s.out_of_order);
  }
}

}  // namespace eyecontact::vision
