#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <thread>

#include "eyecontact/runtime/realtime.hpp"

namespace eyecontact {
namespace {

TEST(Realtime, NothingIsRequestedAtPriorityZero) {
  const RealtimeResult r = request_realtime(0, false);
  EXPECT_FALSE(r.fifo_requested);
  EXPECT_FALSE(r.memlock_requested);
}

TEST(Realtime, FifoIsEitherGrantedForRealOrRefusedWithAReason) {
  // On its own thread, so the test runner keeps its normal scheduling.
  std::thread t([] {
    const RealtimeResult r = request_realtime(10, false);
    EXPECT_TRUE(r.fifo_requested);
    int policy = -1;
    sched_param p{};
    pthread_getschedparam(pthread_self(), &policy, &p);
    if (r.fifo_granted) {
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(p.sched_priority, 10);
      EXPECT_TRUE(r.fifo_error.empty());
    } else {
      EXPECT_NE(policy, SCHED_FIFO);
      EXPECT_FALSE(r.fifo_error.empty());  // the warning has something to say
    }
  });
  t.join();
}

TEST(Realtime, AnImpossiblePriorityIsRefusedNotFatal) {
  std::thread t([] {
    const RealtimeResult r = request_realtime(1000, false);
    EXPECT_FALSE(r.fifo_granted);
    EXPECT_FALSE(r.fifo_error.empty());
  });
  t.join();
}

}  // namespace
}  // namespace eyecontact
