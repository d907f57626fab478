#include <gtest/gtest.h>
#include <csignal>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/session.hpp"
#include "eyecontact/runtime/signals.hpp"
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

// A console's override and a signal's make the same record, each naming its source; abort wins
// over next, and one is taken once.
TEST(Session, RecordsEachOperatorOverrideWithItsSource) {
  VirtualClock clock(0s);
  Channels ch{QueueConfig{}};
  test_support::MemorySink sink;
  install_stop_signals();
  reset_stop();
  Session s(SessionInfo{}, ch, sink, clock.now());
  raise_operator_override(OperatorOverride::kForceNext, OverrideSource::kConsole);
  s.update(clock.now());
  raise(SIGUSR1);
  clock.advance_by(1s);
  s.update(clock.now());
  raise_operator_override(OperatorOverride::kForceNext, OverrideSource::kConsole);
  raise(SIGUSR2);
  clock.advance_by(1s);
  s.update(clock.now());
  s.update(clock.now());  // taken once: nothing more
  ASSERT_EQ(sink.lines.size(), 3u);
  const auto a = nlohmann::json::parse(sink.lines[0]);
  const auto b = nlohmann::json::parse(sink.lines[1]);
  const auto c = nlohmann::json::parse(sink.lines[2]);
  EXPECT_EQ(a["type"], "operator");
  EXPECT_EQ(a["action"], "next");
  EXPECT_EQ(a["source"], "console");
  EXPECT_EQ(b["action"], "next");
  EXPECT_EQ(b["source"], "signal");
  EXPECT_DOUBLE_EQ(b["t"].get<double>(), 1.0);
  EXPECT_EQ(c["action"], "abort");  // abort wins over the console's next
  EXPECT_EQ(c["source"], "signal");
  EXPECT_EQ(take_operator_request().op, OperatorOverride::kNone);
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
