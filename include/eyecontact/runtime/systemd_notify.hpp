#pragma once
// The sd_notify protocol (Type=notify): READY=1 when the loop runs, WATCHDOG=1 from the loop
// itself (a hung loop stops the pings and systemd restarts the service), STOPPING=1 on the way
// out. The socket is opened once at start-up; each notification is one non-blocking sendto()
// of a fixed string, so the watchdog ping is safe in the 30 Hz tick (no allocation, no wait).
// Without NOTIFY_SOCKET every call is a no-op.

#include <optional>
#include <string>
#include <string_view>

#include "eyecontact/core/clock.hpp"

namespace eyecontact {

class SystemdNotifier {
 public:
  SystemdNotifier();  // reads NOTIFY_SOCKET and WATCHDOG_USEC (libsystemd's sd_watchdog_enabled)
  ~SystemdNotifier();
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  bool enabled() const { return fd_ >= 0; }
  // The watchdog timeout systemd expects pings within, if enabled.
  std::optional<Nanos> watchdog_timeout() const { return watchdog_; }

  void ready() noexcept { send("READY=1"); }
  void stopping() noexcept { send("STOPPING=1"); }
  void status(const std::string& text) noexcept;  // not for the tick (builds a string)
  // Sends WATCHDOG=1 if half the watchdog timeout has passed since the last ping.
  void watchdog_if_due(Nanos now) noexcept;
  std::uint64_t watchdog_pings() const { return pings_; }

 private:
  void send(std::string_view message) noexcept;
  int fd_ = -1;
  std::string address_;  // sockaddr_un path ('@' prefix = abstract)
  std::optional<Nanos> watchdog_;
  Nanos last_ping_{std::numeric_limits<std::int64_t>::min() / 2};
  std::uint64_t pings_ = 0;
};

}  // namespace eyecontact
