#pragma once
// SpscQueue<T>: bounded, lock-free, wait-free hand-off. ONE producer thread, ONE consumer thread.
//
// Capacity is fixed at construction (the only allocation); try_push/try_pop never allocate, never
// block and may be called from the 30 Hz tick. Drop policy: when full, try_push rejects the NEW
// element and counts it in dropped() — the producer cannot safely evict from the consumer's side,
// and for sensor streams losing the newest sample while the consumer is stalled is the honest
// signal (the consumer sees the drop counter grow). Use LatestBox where only the latest value
// matters. Debug builds assert the one-producer/one-consumer contract.

#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "eyecontact/core/thread_contract.hpp"

namespace eyecontact {

template <class T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity) : ring_(capacity), capacity_(capacity) {}
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  // Producer side. Returns false (and counts a drop) when the queue is full.
  bool try_push(const T& value) {
    producer_.check();
    if (ring_.push(value)) {
      pushed_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  // Consumer side. Copies the oldest element into out; false when empty.
  bool try_pop(T& out) {
    consumer_.check();
    return ring_.pop(out);
  }
  std::optional<T> try_pop() {
    T v;
    if (try_pop(v)) return v;
    return std::nullopt;
  }
  // Consumer side: calls f(const T&) for every element available now; returns how many.
  template <class F>
  std::size_t drain(F&& f) {
    consumer_.check();
    return ring_.consume_all(f);
  }

  // Hands both sides to whichever threads use them next (debug builds check the contract): for a
  // pipeline that steps on one thread and then starts its workers. Call it while neither side is
  // in use.
  void release_sides() {
    producer_.release();
    consumer_.release();
  }

  std::size_t capacity() const { return capacity_; }
  std::size_t size_approx() const { return ring_.read_available(); }  // consumer's view
  std::uint64_t pushed() const { return pushed_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  boost::lockfree::spsc_queue<T> ring_;
  std::size_t capacity_;
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> dropped_{0};
  ThreadOwner producer_;
  ThreadOwner consumer_;
};

}  // namespace eyecontact
