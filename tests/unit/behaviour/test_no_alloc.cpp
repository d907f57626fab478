// The SRM and the FSM run in the 30 Hz tick, which must not touch the heap: this binary replaces
// the global operator new to count allocations while armed, then runs whole episodes.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "test_support/counting_new.hpp"

#include "eyecontact/behaviour/fsm.hpp"
#include "eyecontact/behaviour/srm.hpp"

using eyecontact::test_support::g_allocations;
using eyecontact::test_support::t_counting;

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

class CountingSink final : public RecordSink {
 public:
  bool submit(Record& r) override {
    ++count;
    return !r.overflowed();
  }
  int count = 0;
};

TEST(BehaviourNoAlloc, SrmAndFsmTicksDoNotAllocate) {
  for (const char* name : {"M1", "M3", "M4"}) {
    CountingSink sink;
    Srm srm;
    SituationRecorder recorder;
    EyeContactFsm fsm(FsmParams{}, *default_method_table().find(name), sink);
    FsmInput in;
    g_allocations = 0;
    std::uint32_t done_seq = 0;
    for (int i = 0; i < 30 * 80 && !fsm.done(); ++i) {
      const Nanos now = i * 33'333'333ns;
      t_counting = i > 0;
      BodySet b;
      b.stamp = now;
      b.count = 1;
      b.bodies[0].pose = Pose2{0.0, 0.0, 0.5};
      srm.on_bodies(b);
      HeadObservation h;
      h.stamp = now;
      h.visible = true;
      h.z_m = 1.2;
      h.yaw_rad = 0.9;
      srm.on_head(h);
      const SituationEstimate e = srm.estimate(now);
      recorder.observe(e, sink);
      in.now = now;
      in.situation = e.recognised;
      in.target_present = true;
      in.motion_done_seq = in.speech_done_seq = done_seq;
      in.gaze_crossing = now > 68s && now < 70s;  // answers the RT (or nothing, for M1)
      for (const Command& c : fsm.tick(in)) done_seq = c.seq;
      t_counting = false;
    }
    EXPECT_TRUE(fsm.done()) << name;
    EXPECT_GT(sink.count, 5) << name;
    EXPECT_EQ(g_allocations.load(), 0u) << name;
  }
}

}  // namespace
}  // namespace eyecontact
