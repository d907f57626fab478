#pragma once
// DeviceHealth: how a device's driver tells the loop that the device works, has stopped working
// (and why), and how much garbage it has thrown away — without a lock and without allocating.
// The driver's thread writes, the 30 Hz loop reads snapshot() and turns changes into `fault`
// records and the FSM's hold (devices/fault_monitor.hpp).
//
// Counting: `downs` counts failures — a working device that stops, or a device that fails before
// it ever worked (absent at start-up). Retries while it stays down are not counted again, so a
// pulled cable is one fault however many reopen attempts the backoff makes. `busy` counts the
// outages in which a reopen found the port owned by another process (kBusy), once each: that is
// news even while the device is down for another reason — someone else has taken the robot's
// device — and the loop records it as a fault of its own.

#include <atomic>
#include <cstdint>
#include <string_view>

namespace eyecontact {

enum class DeviceFault : std::uint8_t {
  kNone,
  kUnplugged,    // end of file / hang-up on the line: the cable went (device node vanished)
  kIoError,      // EIO and other read/write errors
  kOpenFailed,   // the device node cannot be opened (ENOENT while it is gone)
  kSilent,       // the device stopped answering (no scan, no reply, no frame in time)
  kGarbage,      // replies that are not what the protocol allows (dropped, resynchronised)
  kHardware,     // the device reports its own malfunction (URG status 50..97)
  kLostSettings, // the device answers as after a power cycle (PTU echo/verbose back on)
  kBusy,         // the port is owned (locked) by another process: a second daemon or a probe
};
std::string_view to_string(DeviceFault f);

struct HealthSnapshot {
  bool up = false;          // delivering (scans, replies, frames)
  DeviceFault last = DeviceFault::kNone;  // why it went down the last time
  std::uint64_t downs = 0;    // failures so far
  std::uint64_t garbage = 0;  // garbage items so far (lines, dropped scans, resyncs)
  std::uint64_t busy = 0;     // outages in which the port was found owned by another process
};

class DeviceHealth {
 public:
  // Driver thread. The device works (again).
  void up() {
    failing_ = false;
    busy_counted_ = false;
    up_.store(true, std::memory_order_release);
  }
  // Driver thread. The device stopped working (or failed before it worked), for `why`.
  void down(DeviceFault why) {
    if (why == DeviceFault::kBusy && !busy_counted_) {
      busy_counted_ = true;
      busy_.fetch_add(1, std::memory_order_release);
    }
    if (failing_) return;  // already counted: a retry that failed again
    failing_ = true;
    last_.store(static_cast<std::uint8_t>(why), std::memory_order_relaxed);
    up_.store(false, std::memory_order_relaxed);
    downs_.fetch_add(1, std::memory_order_release);
  }
  // Driver thread. `n` replies/lines/scans thrown away as garbage while the device works.
  void garbage(std::uint64_t n = 1) { garbage_.fetch_add(n, std::memory_order_release); }

  // Any thread (the loop).
  HealthSnapshot snapshot() const {
    HealthSnapshot s;
    s.downs = downs_.load(std::memory_order_acquire);
    s.garbage = garbage_.load(std::memory_order_acquire);
    s.busy = busy_.load(std::memory_order_acquire);
    s.up = up_.load(std::memory_order_acquire);
    s.last = static_cast<DeviceFault>(last_.load(std::memory_order_relaxed));
    return s;
  }

 private:
  std::atomic<bool> up_{false};
  std::atomic<std::uint8_t> last_{0};
  std::atomic<std::uint64_t> downs_{0};
  std::atomic<std::uint64_t> garbage_{0};
  std::atomic<std::uint64_t> busy_{0};
  bool failing_ = false;       // driver thread only
  bool busy_counted_ = false;  // driver thread only: this outage's kBusy is counted
};

}  // namespace eyecontact
