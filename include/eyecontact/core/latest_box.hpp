#pragma once
// LatestBox<T>: the latest value of a stream. ONE writer thread, ONE reader thread.
//
// A triple buffer: the writer fills a private slot and publishes it with one atomic exchange; the
// reader takes the newest published slot with another. Both sides are wait-free, never allocate
// and never block, so either may be the 30 Hz tick. Older values that the reader never saw are
// overwritten by design (counted in overwritten()), which is the right policy for "where is the
// person now" but not for records — those use SpscQueue or the record writer.

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "eyecontact/core/thread_contract.hpp"

namespace eyecontact {

template <class T>
class LatestBox {
  static_assert(std::is_copy_assignable_v<T>);

 public:
  LatestBox() = default;
  LatestBox(const LatestBox&) = delete;
  LatestBox& operator=(const LatestBox&) = delete;

  // Writer side.
  void publish(const T& value) {
    writer_.check();
    slots_[back_] = value;
    const std::uint32_t prev =
        middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    if (prev & kFresh) overwritten_.fetch_add(1, std::memory_order_relaxed);
    back_ = prev & kIndex;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  // Hands both sides to whichever threads use them next (see SpscQueue::release_sides).
  void release_sides() {
    writer_.release();
    reader_.release();
  }

  // Reader side. If a value newer than the last read exists, copies it into out and returns true;
  // otherwise leaves out untouched and returns false.
  bool take(T& out) {
    reader_.check();
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    const std::uint32_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    out = slots_[front_];
    return true;
  }

  std::uint64_t published() const { return published_.load(std::memory_order_relaxed); }
  std::uint64_t overwritten() const { return overwritten_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint32_t kIndex = 0x3;
  static constexpr std::uint32_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::uint32_t back_ = 0;                // writer's slot
  std::atomic<std::uint32_t> middle_{1};  // shared slot + fresh flag
  std::uint32_t front_ = 2;               // reader's slot
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> overwritten_{0};
  ThreadOwner writer_;
  ThreadOwner reader_;
};

}  // namespace eyecontact
