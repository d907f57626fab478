#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "eyecontact/core/mpsc_queue.hpp"

namespace eyecontact {
namespace {

struct MpscItem {
  std::uint32_t producer = 0;
  std::uint32_t seq = 0;
  std::uint64_t check = 0;
};

TEST(MpscQueue, CapacityIsAPowerOfTwoAndFullIsRefused) {
  MpscQueue<int> q(5);
  EXPECT_EQ(q.capacity(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(8));
  int v = -1;
  ASSERT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(q.try_push(8));  // the freed cell is reused
  for (int want = 1; want <= 8; ++want) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, want);
  }
  EXPECT_FALSE(q.try_pop(v));
}

TEST(MpscQueue, FourProducersOneConsumerLoseNothingAndKeepEachProducersOrder) {
  constexpr std::uint32_t kProducers = 4, kEach = 50000;
  MpscQueue<MpscItem> q(256);
  std::vector<std::thread> producers;
  for (std::uint32_t p = 0; p < kProducers; ++p) {
    producers.emplace_back([&, p] {
      for (std::uint32_t i = 0; i < kEach; ++i) {
        const MpscItem it{p, i, (std::uint64_t{p} << 32) ^ (i * 2654435761u)};
        while (!q.try_push(it)) std::this_thread::yield();
      }
    });
  }
  std::vector<std::uint32_t> next(kProducers, 0);
  std::uint64_t received = 0;
  bool ordered = true, intact = true;
  MpscItem it;
  while (received < std::uint64_t{kProducers} * kEach) {
    if (!q.try_pop(it)) {
      std::this_thread::yield();
      continue;
    }
    intact = intact && it.check == ((std::uint64_t{it.producer} << 32) ^ (it.seq * 2654435761u));
    ordered = ordered && it.seq == next[it.producer];
    next[it.producer] = it.seq + 1;
    ++received;
  }
  for (auto& t : producers) t.join();
  EXPECT_TRUE(intact);
  EXPECT_TRUE(ordered);
  EXPECT_FALSE(q.try_pop(it));
}

}  // namespace
}  // namespace eyecontact
