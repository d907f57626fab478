// The sim's per-step calls never touch the heap (they run inside the 30 Hz lockstep loop).
#include <gtest/gtest.h>

#include "test_support/counting_new.hpp"

#include "eyecontact/sim/participant.hpp"
#include "eyecontact/sim/sensors.hpp"
#include "unit/sim/sim_support.hpp"

namespace eyecontact::sim {
namespace {

TEST(SimNoAlloc, StepObserveAndSceneDoNotAllocate) {
  const Config c = test::sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  VirtualParticipant vp(room, ParticipantParams::from_config(c));
  HeadSensor sensor(room, HeadSensorParams::from_config(c));
  const FdmModel fdm(room, FdmModelParams::from_config(c));
  const LaserSceneParams lp = LaserSceneParams::from_config(c);
  std::array<scip::SceneEllipse, 2> people{};
  int frontal = 0;
  test_support::t_counting = true;
  for (int i = 0; i < 30 * 600; ++i) {
    ParticipantInput in;
    const int phase = i % 600;
    in.set(Action::HT, phase > 60 && phase < 90);
    in.set(Action::HS, phase > 200 && phase < 230);
    in.set(Action::RT, phase > 320 && phase < 350);
    in.set(Action::BLINK, phase > 360 && phase < 450);
    const ParticipantState& st = vp.step(in, test::kDt);
    const HeadObservation o = sensor.observe(st, from_seconds(st.t_s), test::kDt);
    frontal += fdm.frontal_face(st, 1.9) + o.visible;
    scene_people(st, lp, people);
    Record r = make_truth_record(st.t_s, st);
    (void)r.line();
  }
  test_support::t_counting = false;
  EXPECT_EQ(test_support::g_allocations.load(), 0u);
  EXPECT_GT(frontal, 0);
}

}  // namespace
}  // namespace eyecontact::sim
