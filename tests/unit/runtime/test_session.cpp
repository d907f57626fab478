#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/session.hpp"
#include "test_support/memory_sink.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

TEST(Session, EndsAtItsDurationOnTheSessionClock) {
  VirtualClock clock(100s);
  Channels ch{QueueConfig{}};
  test_support::MemorySink sink;
  SessionInfo info;
  info.duration = 2s;
  info.observe = 1s;
  Session s(info, ch, sink, clock.now());
  EXPECT_TRUE(s.observing(clock.now()));
  s.update(clock.now());
  EXPECT_FALSE(s.done());
  clock.advance_by(1500ms);
  EXPECT_FALSE(s.observing(clock.now()));
  EXPECT_DOUBLE_EQ(s.t(clock.now()), 1.5);
  s.update(clock.now());
  EXPECT_FALSE(s.done());
  clock.advance_by(500ms);
  s.update(clock.now());
  EXPECT_TRUE(s.done());
}

TEST(Session, ReadsTheLatestInputsAndRecordsMeasuredPtuPositionInDegrees) {
  VirtualClock clock(0s);
  Channels ch{QueueConfig{}};
  test_support::MemorySink sink;
  Session s(SessionInfo{}, ch, sink, clock.now());

  s.read(clock.now());
  EXPECT_FALSE(s.world().ptu.has_value());
  s.write(clock.now());
  EXPECT_TRUE(sink.lines.empty());  // nothing measured, nothing recorded

  PtuState st;
  st.connected = true;
  st.pan_rad = deg_to_rad(30);
  st.tilt_rad = deg_to_rad(-10);
  ch.ptu_state.publish(st);
  BodySet b;
  b.count = 1;
  b.bodies[0].pose.x_m = 1.25;
  ch.bodies.publish(b);
  clock.advance_by(250ms);
  s.read(clock.now());
  s.write(clock.now());
  ASSERT_TRUE(s.world().bodies.has_value());
  EXPECT_DOUBLE_EQ(s.world().bodies->bodies[0].pose.x_m, 1.25);
  ASSERT_EQ(sink.lines.size(), 1u);
  const auto j = nlohmann::json::parse(sink.lines[0]);
  EXPECT_EQ(j["type"], "ptu");
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 0.25);
  EXPECT_NEAR(j["pan_deg"].get<double>(), 30.0, 1e-3);
  EXPECT_NEAR(j["tilt_deg"].get<double>(), -10.0, 1e-3);

  s.read(clock.now());  // no new state: no second record
  s.write(clock.now());
  EXPECT_EQ(sink.lines.size(), 1u);
}

}  // namespace
}  // namespace eyecontact
