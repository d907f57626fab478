#pragma once
// Debug-build check of "one producer thread, one consumer thread" contracts: the first thread to
// use a side claims it; any other thread afterwards trips an assertion. Compiles to nothing in
// release builds.

#include <atomic>
#include <cassert>
#include <thread>

namespace eyecontact {

class ThreadOwner {
 public:
#ifndef NDEBUG
  void check() {
    const std::thread::id self = std::this_thread::get_id();
    std::thread::id expected{};
    if (!owner_.compare_exchange_strong(expected, self, std::memory_order_relaxed)) {
      assert(expected == self && "thread contract violated: side used from a second thread");
    }
  }
  // Hands the side to whichever thread uses it next (for orderly hand-over at start-up).
  void release() { owner_.store(std::thread::id{}, std::memory_order_relaxed); }

 private:
  std::atomic<std::thread::id> owner_{};
#else
  void check() {}
  void release() {}
#endif
};

}  // namespace eyecontact
