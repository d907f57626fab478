#pragma once
// HDTM alternative (vision.source: udp): head poses from another tracker as UDP datagrams (format:
// head_datagram.hpp), on vision.udp.bind:port (loopback by default). A thin POSIX-socket shell
// around HeadDatagramReceiver; malformed and out-of-order datagrams are counted and dropped
// (the first of each kind is logged on the `head` logger, then every 1000th). Datagrams from a
// source outside vision.udp.allow_from are dropped and counted the same way, the warning naming
// the source and the key — in a shell as under systemd, whose IP filter (IPAddressAllow=, from
// `eyecontact service-network`) drops them before they arrive. One thread calls read() (the
// camera-capture thread, in place of CameraHeadSource).

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/vision/head_datagram.hpp"
#include "eyecontact/vision/head_source.hpp"

namespace eyecontact::vision {

class UdpHeadSource final : public HeadSource {
 public:
  // Binds the socket; throws std::runtime_error naming the address when that fails.
  UdpHeadSource(const Config& config, Clock& clock);
  ~UdpHeadSource() override;
  UdpHeadSource(const UdpHeadSource&) = delete;
  UdpHeadSource& operator=(const UdpHeadSource&) = delete;

  // The next accepted datagram within `timeout`; false when none came.
  bool read(HeadObservation& out, std::chrono::milliseconds timeout) override;
  const HeadDatagramReceiver::Stats& stats() const { return receiver_.stats(); }
  // The bound port (useful with port 0 in tests).
  int port() const { return port_; }
  // Datagrams dropped because their source is not in vision.udp.allow_from.
  std::uint64_t refused() const { return refused_; }

 private:
  Clock& clock_;
  HeadDatagramReceiver receiver_;
  std::vector<Ipv4Prefix> allow_from_;
  std::string allow_from_text_;
  std::uint64_t refused_ = 0;
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace eyecontact::vision
