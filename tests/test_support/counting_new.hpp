#pragma once
// Replaces the global operator new/delete to count the allocations a thread makes while it has
// counting armed. Include in exactly ONE source file of a test binary (it defines the operators);
// the test arms `t_counting` around the code that must not touch the heap.

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace eyecontact::test_support {
inline thread_local bool t_counting = false;
inline std::atomic<std::uint64_t> g_allocations{0};
}  // namespace eyecontact::test_support

void* operator new(std::size_t n) {
  if (eyecontact::test_support::t_counting)
    eyecontact::test_support::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
