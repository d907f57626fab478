#pragma once
// HDTM alternative (vision.source: udp): head poses from another tracker as UDP datagrams (format:
// head_datagram.hpp), on vision.udp.bind:port (loopback by default). A thin POSIX-socket shell
// around HeadDatagramReceiver; malformed and out-of-order datagrams are counted and dropped
// (the first of each kind is logged on the `head` logger, then every 1000th). One thread calls
// read() (the camera-capture thread, in place of CameraHeadSource).

#include <chrono>
#include <cstdint>
#include <stdexcept>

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

 private:
  Clock& clock_;
  HeadDatagramReceiver receiver_;
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace eyecontact::vision
