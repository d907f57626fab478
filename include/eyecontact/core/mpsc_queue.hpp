#pragma once
// MpscQueue<T>: bounded, lock-free queue for MANY producer threads and ONE consumer thread.
//
// The experiment record's hand-off: every thread that writes records pushes here; the record
// writer thread pops. A ring of cells, each with a sequence number that says whose turn the cell
// is (Vyukov's bounded-queue scheme): a producer claims a slot with one CAS on the tail and
// publishes it with a release store; the consumer takes it with an acquire load. No allocation
// after construction, no locks, no blocking; try_push fails (returns false) when the ring is
// full and the caller counts that. Capacity is rounded up to a power of two.

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>

#include "eyecontact/core/thread_contract.hpp"

namespace eyecontact {

template <class T>
class MpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "cells are copied, never constructed in place");

 public:
  explicit MpscQueue(std::size_t capacity)
      : mask_(std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity) - 1),
        cells_(std::make_unique<Cell[]>(mask_ + 1)) {
    for (std::size_t i = 0; i <= mask_; ++i) cells_[i].seq.store(i, std::memory_order_relaxed);
  }
  MpscQueue(const MpscQueue&) = delete;
  MpscQueue& operator=(const MpscQueue&) = delete;

  // Any thread. False when full.
  bool try_push(const T& value) {
    std::size_t pos = tail_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& c = cells_[pos & mask_];
      const std::size_t seq = c.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
      if (diff == 0) {
        if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          c.value = value;
          c.seq.store(pos + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // the consumer has not freed this cell yet: full
      } else {
        pos = tail_.load(std::memory_order_relaxed);
      }
    }
  }

  // The one consumer thread. False when empty.
  bool try_pop(T& out) {
    consumer_.check();
    Cell& c = cells_[head_ & mask_];
    const std::size_t seq = c.seq.load(std::memory_order_acquire);
    if (static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(head_ + 1) < 0) return false;
    out = c.value;
    c.seq.store(head_ + mask_ + 1, std::memory_order_release);
    ++head_;
    return true;
  }

  std::size_t capacity() const { return mask_ + 1; }

 private:
  struct Cell {
    std::atomic<std::size_t> seq{0};
    T value{};
  };
  const std::size_t mask_;
  std::unique_ptr<Cell[]> cells_;
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::size_t head_ = 0;  // consumer only
  ThreadOwner consumer_;
};

}  // namespace eyecontact
