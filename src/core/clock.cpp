#include "eyecontact/core/clock.hpp"

#include <cerrno>
#include <ctime>

namespace eyecontact {
namespace {

Nanos read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return Nanos{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec};
}

void sleep_on(clockid_t id, Nanos t) {
  if (t.count() <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.count() / 1'000'000'000LL);
  ts.tv_nsec = static_cast<long>(t.count() % 1'000'000'000LL);
  // Absolute deadline: immune to drift. EINTR returns to the caller, which re-checks its flags
  // (this is how SIGTERM ends the 30 Hz loop within a tick).
  clock_nanosleep(id, TIMER_ABSTIME, &ts, nullptr);
}

}  // namespace

Nanos SteadyClock::now() const { return read_clock(CLOCK_MONOTONIC); }
void SteadyClock::sleep_until(Nanos t) { sleep_on(CLOCK_MONOTONIC, t); }

Nanos WallClock::now() const { return read_clock(CLOCK_REALTIME); }
void WallClock::sleep_until(Nanos t) { sleep_on(CLOCK_REALTIME, t); }

void VirtualClock::advance_to(Nanos t) {
  std::int64_t cur = now_ns_.load(std::memory_order_relaxed);
  while (t.count() > cur &&
         !now_ns_.compare_exchange_weak(cur, t.count(), std::memory_order_acq_rel)) {
  }
}

}  // namespace eyecontact
