#pragma once
// The one clock interface of eyecontact. Nothing outside src/core/clock.cpp reads the system
// clocks: components take a Clock& and ask it, so the same code runs on the robot (steady),
// against wall time (log stamps) or in lockstep simulation on a virtual clock.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace eyecontact {

using Nanos = std::chrono::nanoseconds;

// Seconds as a double, for records and logs only (the code keeps integer nanoseconds).
constexpr double to_seconds(Nanos t) { return std::chrono::duration<double>(t).count(); }
constexpr Nanos from_seconds(double s) {
  return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s));
}

class Clock {
 public:
  virtual ~Clock() = default;
  // Time since the clock's epoch. Monotonic for Steady and Virtual.
  virtual Nanos now() const = 0;
  // Blocks the calling thread until now() >= t (returns at once if already past). May return
  // early when interrupted by a signal; callers re-check their condition and call again.
  virtual void sleep_until(Nanos t) = 0;
  // True when time only moves when someone advances it (lockstep simulation).
  virtual bool is_virtual() const { return false; }
};

// CLOCK_MONOTONIC: the session clock of the real-time daemon.
class SteadyClock final : public Clock {
 public:
  Nanos now() const override;
  void sleep_until(Nanos t) override;
};

// CLOCK_REALTIME: dates of session folders and the wall time in session_start.
class WallClock final : public Clock {
 public:
  Nanos now() const override;
  void sleep_until(Nanos t) override;
};

// Time moves only through advance_to()/sleep_until(). Sleeping jumps the clock forward, which
// is exactly what a lockstep simulation wants: "as fast as the CPU allows". Thread-safe reads.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(Nanos start = Nanos{0}) : now_ns_(start.count()) {}
  Nanos now() const override { return Nanos{now_ns_.load(std::memory_order_acquire)}; }
  void sleep_until(Nanos t) override { advance_to(t); }
  bool is_virtual() const override { return true; }
  // Moves the clock to t if t is later than now (never backwards).
  void advance_to(Nanos t);
  void advance_by(Nanos d) { advance_to(now() + d); }

 private:
  std::atomic<std::int64_t> now_ns_;
};

// A device's time in lockstep simulation: never behind the session's clock, and moved ahead of it
// only by the device's own waits (a driver awaiting a reply during bring-up, a reconnect
// backoff). The session clock itself is never moved, so a device's dialogue cannot shift the
// loop's time; the device simply lives slightly in the future until the session catches up.
// One thread (the device's stage).
class DeviceClock final : public Clock {
 public:
  explicit DeviceClock(const Clock& session) : session_(session) {}
  Nanos now() const override { return std::max(session_.now(), own_); }
  void sleep_until(Nanos t) override { own_ = std::max(own_, t); }
  bool is_virtual() const override { return true; }

 private:
  const Clock& session_;
  Nanos own_{std::numeric_limits<std::int64_t>::min()};
};

}  // namespace eyecontact
