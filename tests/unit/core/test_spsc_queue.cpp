#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "eyecontact/core/spsc_queue.hpp"

namespace eyecontact {
namespace {

struct Item {
  std::uint64_t seq = 0;
  std::uint64_t check = 0;  // seq * 31 + 7: a torn copy would not match
};

TEST(SpscQueue, FullQueueRejectsNewestAndCountsTheDrop) {
  SpscQueue<int> q(3);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_TRUE(q.try_push(3));
  EXPECT_FALSE(q.try_push(4));
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_EQ(q.pushed(), 3u);
  int v = 0;
  ASSERT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 1);  // the oldest survives; the newest was the one dropped
  std::vector<int> rest;
  EXPECT_EQ(q.drain([&](int x) { rest.push_back(x); }), 2u);
  EXPECT_EQ(rest, (std::vector<int>{2, 3}));
  EXPECT_FALSE(q.try_pop().has_value());
}

TEST(SpscQueue, TwoThreadsDeliverEveryItemInOrderOrCountIt) {
  constexpr std::uint64_t kItems = 200000;
  SpscQueue<Item> q(64);
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i) q.try_push(Item{i, i * 31 + 7});
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0, last = 0;
  bool first = true, in_order = true, intact = true;
  Item it;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    if (q.try_pop(it)) {
      intact = intact && it.check == it.seq * 31 + 7;
      in_order = in_order && (first || it.seq > last);
      first = false;
      last = it.seq;
      ++received;
    } else if (finished) {
      break;
    }
  }
  producer.join();
  EXPECT_TRUE(intact);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(received + q.dropped(), kItems);  // nothing vanishes without being counted
  EXPECT_EQ(q.pushed(), received);
}

TEST(SpscQueue, LosslessWhenTheConsumerKeepsUp) {
  constexpr int kItems = 50000;
  SpscQueue<int> q(1024);
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) {
      while (!q.try_push(i)) std::this_thread::yield();
    }
  });
  long long sum = 0;
  int n = 0;
  while (n < kItems) {
    int v;
    if (q.try_pop(v)) {
      sum += v;
      ++n;
    }
  }
  producer.join();
  EXPECT_EQ(sum, static_cast<long long>(kItems) * (kItems - 1) / 2);
  EXPECT_EQ(q.pushed(), static_cast<std::uint64_t>(kItems));
}

}  // namespace
}  // namespace eyecontact
