#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "eyecontact/core/latest_box.hpp"

namespace eyecontact {
namespace {

struct Pose {
  std::uint64_t seq = 0;
  double a = 0, b = 0, c = 0;  // all equal to seq: a torn read would show different values
};

TEST(LatestBox, TakeReturnsTheNewestOnceAndCountsOverwrites) {
  LatestBox<int> box;
  int v = -1;
  EXPECT_FALSE(box.take(v));
  box.publish(1);
  box.publish(2);
  box.publish(3);
  ASSERT_TRUE(box.take(v));
  EXPECT_EQ(v, 3);
  EXPECT_FALSE(box.take(v));  // nothing new
  EXPECT_EQ(v, 3);
  EXPECT_EQ(box.overwritten(), 2u);
  EXPECT_EQ(box.published(), 3u);
}

TEST(LatestBox, ReaderNeverSeesATornOrOlderValue) {
  constexpr std::uint64_t kWrites = 300000;
  LatestBox<Pose> box;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      const double d = static_cast<double>(i);
      box.publish(Pose{i, d, d, d});
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, reads = 0;
  bool ok = true;
  Pose p;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    if (box.take(p)) {
      const double d = static_cast<double>(p.seq);
      ok = ok && p.a == d && p.b == d && p.c == d && p.seq > last;
      last = p.seq;
      ++reads;
    } else if (finished) {
      break;
    }
  }
  writer.join();
  EXPECT_TRUE(ok);
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(last, kWrites);  // the final value is always delivered
}

}  // namespace
}  // namespace eyecontact
