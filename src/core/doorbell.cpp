#include "eyecontact/core/doorbell.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <system_error>

namespace eyecontact {

Doorbell::Doorbell() : fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
}

Doorbell::~Doorbell() {
  if (fd_ >= 0) close(fd_);
}

void Doorbell::ring() noexcept {
  if (silent_.load(std::memory_order_relaxed)) return;
  const std::uint64_t one = 1;
  // EAGAIN only when the counter is near 2^64: it is rung already, nothing to do.
  [[maybe_unused]] const ssize_t n = write(fd_, &one, sizeof one);
}

bool Doorbell::wait(std::chrono::milliseconds timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const int r = poll(&p, 1, static_cast<int>(timeout.count()));
  if (r <= 0) return false;
  std::uint64_t v = 0;
  return read(fd_, &v, sizeof v) == static_cast<ssize_t>(sizeof v);
}

}  // namespace eyecontact
