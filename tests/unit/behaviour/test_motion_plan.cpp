// PTUCM plans: HT/AWAY one waypoint, HS three, sent one after another on acknowledged stops,
// always inside the limits.
#include <gtest/gtest.h>

#include <vector>

#include "eyecontact/behaviour/motion_plan.hpp"

namespace eyecontact {
namespace {

// A unit that acknowledges at once and arrives `ticks_to_arrive` ticks later.
struct FakeUnit {
  PtuState state{Nanos{0}, true, false, 0.0, 0.0, 0, {}};
  double target = 0.0;
  int remaining = 0;
  std::vector<PtuCommand> received;
  void send(const PtuCommand& c, int ticks_to_arrive) {
    received.push_back(c);
    state.last_seq = c.seq;
    target = c.pan_rad;
    remaining = ticks_to_arrive;
    state.moving = true;
  }
  void tick() {
    if (remaining > 0 && --remaining == 0) {
      state.pan_rad = target;
      state.moving = false;
    }
  }
};

Command cmd(Command::Kind kind, std::uint32_t seq, double pan_rad = 0.0, double speed_rad_s = 0.0,
            double amplitude_rad = 0.0) {
  Command c;
  c.kind = kind;
  c.seq = seq;
  c.pan_rad = pan_rad;
  c.speed_rad_s = speed_rad_s;
  c.amplitude_rad = amplitude_rad;
  return c;
}

std::vector<PtuCommand> run(MotionPlanner& planner, FakeUnit& unit, int ticks) {
  for (int i = 0; i < ticks; ++i) {
    PtuCommand out;
    if (planner.tick(&unit.state, out)) unit.send(out, 3);
    unit.tick();
  }
  return unit.received;
}

TEST(MotionPlanner, HeadTurnIsOneMoveAndCompletesItsSeq) {
  MotionPlanner planner;
  FakeUnit unit;
  const Command ht = cmd(Command::Kind::kHeadTurn, 7, deg_to_rad(40.0), deg_to_rad(120.0));
  planner.start(ht);
  const auto sent = run(planner, unit, 10);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_DOUBLE_EQ(sent[0].pan_rad, deg_to_rad(40.0));
  EXPECT_DOUBLE_EQ(sent[0].speed_rad_s, deg_to_rad(120.0));
  EXPECT_EQ(sent[0].kind, PtuCommand::Kind::kMoveTo);
  EXPECT_FALSE(planner.active());
  EXPECT_EQ(planner.done_seq(), 7u);
}

TEST(MotionPlanner, HeadShakeGoesPlusMinusAmplitudeAndBackInOrder) {
  MotionPlanner planner;
  FakeUnit unit;
  const Command hs =
      cmd(Command::Kind::kHeadShake, 3, deg_to_rad(10.0), deg_to_rad(240.0), deg_to_rad(30.0));
  planner.start(hs);
  // Not done while any waypoint is still on its way.
  for (int i = 0; i < 5; ++i) {
    PtuCommand out;
    if (planner.tick(&unit.state, out)) unit.send(out, 3);
    unit.tick();
    EXPECT_EQ(planner.done_seq(), 0u);
  }
  const auto sent = run(planner, unit, 20);
  ASSERT_EQ(sent.size(), 3u);
  EXPECT_NEAR(sent[0].pan_rad, deg_to_rad(40.0), 1e-12);
  EXPECT_NEAR(sent[1].pan_rad, deg_to_rad(-20.0), 1e-12);
  EXPECT_NEAR(sent[2].pan_rad, deg_to_rad(10.0), 1e-12);
  for (const PtuCommand& c : sent) EXPECT_DOUBLE_EQ(c.speed_rad_s, deg_to_rad(240.0));
  EXPECT_LT(sent[0].seq, sent[1].seq);
  EXPECT_LT(sent[1].seq, sent[2].seq);
  EXPECT_EQ(planner.done_seq(), 3u);
  EXPECT_EQ(planner.short_stops(), 0u);
  // The first waypoint starts the PTU's motion meter, the others carry on measuring.
  EXPECT_TRUE(sent[0].start_meter);
  EXPECT_FALSE(sent[1].start_meter);
  EXPECT_FALSE(sent[2].start_meter);
  EXPECT_EQ(planner.meter_seq(), sent[0].seq);
  EXPECT_EQ(planner.plan_seq(), 3u);
}

TEST(MotionPlanner, NeverLeavesThePanAndSpeedLimits) {
  MotionPlanParams p;
  p.pan_min_rad = deg_to_rad(-100.0);
  p.pan_max_rad = deg_to_rad(100.0);
  p.max_speed_rad_s = deg_to_rad(150.0);
  MotionPlanner planner(p);
  FakeUnit unit;
  planner.start(cmd(Command::Kind::kHeadShake, 1, deg_to_rad(90.0), deg_to_rad(240.0),
                 deg_to_rad(30.0)));
  auto sent = run(planner, unit, 30);
  planner.start(cmd(Command::Kind::kHeadTurn, 2, deg_to_rad(-500.0), deg_to_rad(1e6)));
  sent = run(planner, unit, 30);
  ASSERT_EQ(sent.size(), 4u);
  for (const PtuCommand& c : sent) {
    EXPECT_GE(c.pan_rad, p.pan_min_rad);
    EXPECT_LE(c.pan_rad, p.pan_max_rad);
    EXPECT_LE(c.speed_rad_s, p.max_speed_rad_s);
  }
  EXPECT_DOUBLE_EQ(sent[0].pan_rad, deg_to_rad(100.0));  // 120° clamped
  EXPECT_DOUBLE_EQ(sent[3].pan_rad, deg_to_rad(-100.0));
  EXPECT_EQ(planner.done_seq(), 2u);
}

TEST(MotionPlanner, WaitsForTheAckAndTheStopAndIgnoresSpeechAndBlink) {
  MotionPlanner planner;
  PtuState st{Nanos{0}, true, false, 0.0, 0.0, 0, {}};
  planner.start(cmd(Command::Kind::kSay, 1));
  PtuCommand out;
  EXPECT_FALSE(planner.tick(&st, out));
  EXPECT_FALSE(planner.active());
  planner.start(cmd(Command::Kind::kAway, 2, 0.5, 1.0));
  ASSERT_TRUE(planner.tick(nullptr, out));  // the first waypoint goes out even without state
  const std::uint32_t seq = out.seq;
  EXPECT_FALSE(planner.tick(nullptr, out));
  EXPECT_FALSE(planner.tick(&st, out));      // not acknowledged yet
  st.last_seq = seq;
  st.moving = true;
  EXPECT_FALSE(planner.tick(&st, out));      // acknowledged, still moving
  st.moving = false;
  st.pan_rad = 0.3;                          // stopped short: the unit clamped it
  EXPECT_FALSE(planner.tick(&st, out));
  EXPECT_EQ(planner.done_seq(), 2u);
  EXPECT_EQ(planner.short_stops(), 1u);
  st.connected = false;
  planner.start(cmd(Command::Kind::kAway, 3, 0.0, 1.0));
  ASSERT_TRUE(planner.tick(&st, out));
  st.last_seq = out.seq;
  EXPECT_FALSE(planner.tick(&st, out));      // disconnected: no completion
  EXPECT_EQ(planner.done_seq(), 2u);
}

}  // namespace
}  // namespace eyecontact

namespace eyecontact {
namespace {

// A device fault (issue 9): hold() gives the halt and stops the plan; after resume() the
// interrupted waypoint is sent again, and the plan completes where it was going.
TEST(MotionPlannerHold, HaltsAndResendsTheInterruptedWaypoint) {
  MotionPlanner p;
  FakeUnit unit;
  PtuCommand out;
  p.start(cmd(Command::Kind::kHeadShake, 7, 0.2, 4.0, 0.5));
  ASSERT_TRUE(p.tick(&unit.state, out));
  unit.send(out, 3);
  const double first = out.pan_rad;
  PtuCommand halt;
  p.hold(halt);
  EXPECT_EQ(halt.kind, PtuCommand::Kind::kHalt);
  EXPECT_GT(halt.seq, out.seq);
  EXPECT_TRUE(p.held());
  EXPECT_FALSE(p.moving());
  EXPECT_TRUE(p.active());
  unit.send(halt, 1);  // the unit stops where it is
  unit.target = unit.state.pan_rad;
  for (int i = 0; i < 5; ++i) {
    unit.tick();
    EXPECT_FALSE(p.tick(&unit.state, out)) << "a held plan sends nothing";
  }
  p.resume();
  ASSERT_TRUE(p.tick(&unit.state, out));
  EXPECT_EQ(out.kind, PtuCommand::Kind::kMoveTo);
  EXPECT_DOUBLE_EQ(out.pan_rad, first) << "the interrupted waypoint again";
  EXPECT_GT(out.seq, halt.seq);
  unit.send(out, 2);
  // The rest of the shake, then the FSM's seq completes.
  for (int i = 0; i < 50 && p.active(); ++i) {
    unit.tick();
    if (p.tick(&unit.state, out)) unit.send(out, 2);
  }
  EXPECT_FALSE(p.active());
  EXPECT_EQ(p.done_seq(), 7u);
  EXPECT_EQ(unit.received.size(), 5u);  // +A, halt, +A again, −A, centre
  // The meter started once, with the first waypoint; the resent one does not restart it.
  int starts = 0;
  for (const PtuCommand& c : unit.received) starts += c.start_meter ? 1 : 0;
  EXPECT_EQ(starts, 1);
  EXPECT_TRUE(unit.received[0].start_meter);
  EXPECT_EQ(p.meter_seq(), unit.received[0].seq);
}

TEST(MotionPlannerHold, HoldWithoutAPlanIsOnlyAHalt) {
  MotionPlanner p;
  PtuCommand halt, out;
  p.hold(halt);
  EXPECT_EQ(halt.kind, PtuCommand::Kind::kHalt);
  p.resume();
  FakeUnit unit;
  EXPECT_FALSE(p.tick(&unit.state, out));
  EXPECT_FALSE(p.active());
}

}  // namespace
}  // namespace eyecontact
