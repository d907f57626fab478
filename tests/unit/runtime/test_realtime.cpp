#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "eyecontact/runtime/realtime.hpp"
#include "test_support/log_capture.hpp"

namespace eyecontact {
namespace {

using test_support::LogCapture;

// The policy and priority in force on the calling thread, as pthreads and the kernel see it.
struct Scheduling {
  int policy = -1;           // pthread_getschedparam
  int priority = -1;
  int kernel_policy = -1;    // sched_getscheduler on this thread's id
};
Scheduling scheduling_in_force() {
  Scheduling s;
  sched_param p{};
  EXPECT_EQ(pthread_getschedparam(pthread_self(), &s.policy, &p), 0);
  s.priority = p.sched_priority;
  s.kernel_policy = sched_getscheduler(gettid());
  return s;
}

// A refusal leaves the thread as it was: normal scheduling, and one warning that says why.
void expect_refused(const RealtimeResult& r, int priority, const LogCapture& log) {
  EXPECT_FALSE(r.fifo_granted);
  EXPECT_FALSE(r.fifo_error.empty());  // the warning has something to say
  const Scheduling s = scheduling_in_force();
  EXPECT_EQ(s.policy, SCHED_OTHER);
  EXPECT_EQ(s.priority, 0);
  EXPECT_EQ(s.kernel_policy, SCHED_OTHER);
  const auto warnings = log.at(spdlog::level::warn);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].text, "SCHED_FIFO " + std::to_string(priority) + " refused: " +
                                  r.fifo_error + "; running with normal scheduling");
}

TEST(Realtime, NothingIsRequestedAtPriorityZero) {
  LogCapture log("loop");
  const RealtimeResult r = request_realtime(0, false);
  warn_realtime_refusals(r, 0);
  EXPECT_FALSE(r.fifo_requested);
  EXPECT_FALSE(r.memlock_requested);
  EXPECT_TRUE(log.messages().empty());
  EXPECT_EQ(scheduling_in_force().policy, SCHED_OTHER);
}

TEST(Realtime, FifoIsEitherGrantedForRealOrRefusedWithAReason) {
  // On its own thread, so the test runner keeps its normal scheduling. Which branch runs depends
  // on the kernel and the limits (CAP_SYS_NICE, RLIMIT_RTPRIO); each is held to what it implies.
  std::thread t([] {
    LogCapture log("loop");
    const RealtimeResult r = request_realtime(10, false);
    warn_realtime_refusals(r, 10);
    EXPECT_TRUE(r.fifo_requested);
    if (r.fifo_granted) {
      const Scheduling s = scheduling_in_force();
      EXPECT_EQ(s.policy, SCHED_FIFO);
      EXPECT_EQ(s.priority, 10);
      EXPECT_EQ(s.kernel_policy, SCHED_FIFO);
      EXPECT_TRUE(r.fifo_error.empty());
      EXPECT_TRUE(log.messages().empty()) << log.messages()[0].text;
      std::printf("[ branch   ] SCHED_FIFO 10 granted\n");
    } else {
      expect_refused(r, 10, log);
      std::printf("[ branch   ] SCHED_FIFO refused: %s\n", r.fifo_error.c_str());
    }
  });
  t.join();
}

TEST(Realtime, AnImpossiblePriorityIsRefusedNotFatal) {
  // Refused whatever the privileges (SCHED_FIFO priorities end at 99): the refusal branch runs
  // everywhere.
  std::thread t([] {
    LogCapture log("loop");
    const RealtimeResult r = request_realtime(1000, false);
    warn_realtime_refusals(r, 1000);
    EXPECT_TRUE(r.fifo_requested);
    expect_refused(r, 1000, log);
  });
  t.join();
}

}  // namespace
}  // namespace eyecontact
