// SRM rules (paper §4.2), debouncing (paper §4.2 "30 frames") and the geometry
// of α, β, θ in the room frame (core/geometry.hpp).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "eyecontact/behaviour/srm.hpp"
#include "test_support/memory_sink.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

Situation head_rule(double alpha_deg, double beta_deg, double theta_deg = 0.0) {
  SituationInputs in;
  in.person = in.head_visible = in.body_present = true;
  in.alpha_rad = deg_to_rad(alpha_deg);
  in.beta_rad = deg_to_rad(beta_deg);
  in.theta_rad = deg_to_rad(theta_deg);
  return classify_situation(in, SrmParams{});
}

Situation body_rule(double theta_deg) {
  SituationInputs in;
  in.person = in.body_present = true;
  in.theta_rad = deg_to_rad(theta_deg);
  return classify_situation(in, SrmParams{});
}

TEST(SrmRules, AlphaThresholdsBothSigns) {
  for (double sign : {1.0, -1.0}) {
    EXPECT_EQ(head_rule(sign * 0.0, 0), Situation::CFOV);
    EXPECT_EQ(head_rule(sign * 9.9, 0), Situation::CFOV);
    EXPECT_EQ(head_rule(sign * 10.0, 0), Situation::CFOV);
    EXPECT_EQ(head_rule(sign * 10.1, 0), Situation::NPFOV);
    EXPECT_EQ(head_rule(sign * 69.9, 0), Situation::NPFOV);
    EXPECT_EQ(head_rule(sign * 70.0, 0), Situation::NPFOV);
    EXPECT_EQ(head_rule(sign * 70.1, 0), Situation::FPFOV);
    EXPECT_EQ(head_rule(sign * 89.9, 0), Situation::FPFOV);
    EXPECT_EQ(head_rule(sign * 90.0, 0), Situation::FPFOV);
    // Beyond 90° with a body facing the robot: no rule matches.
    EXPECT_EQ(head_rule(sign * 90.1, 0), Situation::UNKNOWN);
  }
}

TEST(SrmRules, BetaThreshold) {
  for (double sign : {1.0, -1.0}) {
    EXPECT_EQ(head_rule(0, sign * 9.9), Situation::CFOV);
    EXPECT_EQ(head_rule(0, sign * 10.0), Situation::CFOV);
    EXPECT_EQ(head_rule(0, sign * 10.1), Situation::UNKNOWN);
    EXPECT_EQ(head_rule(40, sign * 10.0), Situation::NPFOV);
    EXPECT_EQ(head_rule(40, sign * 10.1), Situation::UNKNOWN);
    EXPECT_EQ(head_rule(80, sign * 10.0), Situation::FPFOV);
    EXPECT_EQ(head_rule(80, sign * 10.1), Situation::UNKNOWN);
  }
}

TEST(SrmRules, ThetaThresholdAndHeadLost) {
  for (double sign : {1.0, -1.0}) {
    // Head visible but looking away (|α| > 90°): the body decides.
    EXPECT_EQ(head_rule(sign * 150, 0, sign * 89.9), Situation::UNKNOWN);
    EXPECT_EQ(head_rule(sign * 150, 0, sign * 90.0), Situation::UNKNOWN);
    EXPECT_EQ(head_rule(sign * 150, 0, sign * 90.1), Situation::OFOV);
    EXPECT_EQ(head_rule(sign * 150, 0, sign * 180.0), Situation::OFOV);
    // |β| > 10° with a back-facing body is OFOV, with a facing body UNKNOWN.
    EXPECT_EQ(head_rule(0, 20, sign * 120.0), Situation::OFOV);
  }
  // Head not visible: OFOV whatever the body says (the head is not visible to the camera).
  EXPECT_EQ(body_rule(0.0), Situation::OFOV);
  EXPECT_EQ(body_rule(179.0), Situation::OFOV);
  // A visible head inside the field of view wins over the body (§4.2: body is the fallback).
  EXPECT_EQ(head_rule(5, 0, 120.0), Situation::CFOV);
}

TEST(SrmRules, NoPersonIsUnknown) {
  EXPECT_EQ(classify_situation(SituationInputs{}, SrmParams{}), Situation::UNKNOWN);
}

// A robot head at (0, 1), 1.2 m high; the person's head at (0, 0) at the same height.
SrmParams robot_at_0_1() {
  SrmParams p;
  p.robot_head = Pose2{0.0, 1.0, -kPi / 2};
  p.robot_head_height_m = 1.2;
  return p;
}

HeadObservation head_at_origin(Nanos stamp, double yaw_deg, double pitch_deg = 0.0) {
  HeadObservation h;
  h.stamp = stamp;
  h.visible = true;
  h.z_m = 1.2;
  h.yaw_rad = deg_to_rad(yaw_deg);
  h.pitch_rad = deg_to_rad(pitch_deg);
  h.confidence = 1.0;
  return h;
}

BodySet body_at_origin(Nanos stamp, double yaw_deg, std::uint32_t id = 7) {
  BodySet b;
  b.stamp = stamp;
  b.count = 1;
  b.bodies[0].id = id;
  b.bodies[0].pose = Pose2{0.0, 0.0, deg_to_rad(yaw_deg)};
  b.bodies[0].confidence = 0.9;
  return b;
}

TEST(SrmGeometry, AlphaBetaThetaInTheRoomFrame) {
  Srm srm(robot_at_0_1());
  srm.on_bodies(body_at_origin(0ns, 90.0));
  srm.on_head(head_at_origin(0ns, 90.0));  // looking +y, straight at the robot
  SituationEstimate e = srm.estimate(0ns);
  EXPECT_NEAR(e.alpha_rad, 0.0, 1e-12);
  EXPECT_NEAR(e.beta_rad, 0.0, 1e-12);
  EXPECT_NEAR(e.theta_rad, 0.0, 1e-12);
  EXPECT_EQ(e.raw, Situation::CFOV);

  // Looking +x: the robot is 90° to the person's left, so the gaze is 90° clockwise of it.
  srm.on_head(head_at_origin(0ns, 0.0));
  e = srm.estimate(0ns);
  EXPECT_NEAR(rad_to_deg(e.alpha_rad), -90.0, 1e-9);
  EXPECT_EQ(e.raw, Situation::FPFOV);
  // Looking −x: counter-clockwise of the robot.
  srm.on_head(head_at_origin(0ns, 180.0));
  e = srm.estimate(0ns);
  EXPECT_NEAR(rad_to_deg(e.alpha_rad), 90.0, 1e-9);

  // Pitch: the robot 1 m higher than the head and 1 m away is 45° up.
  SrmParams high = robot_at_0_1();
  high.robot_head_height_m = 2.2;
  Srm srm2(high);
  srm2.on_head(head_at_origin(0ns, 90.0, 45.0));
  e = srm2.estimate(0ns);
  EXPECT_NEAR(e.beta_rad, 0.0, 1e-12);
  srm2.on_head(head_at_origin(0ns, 90.0, 0.0));
  e = srm2.estimate(0ns);
  EXPECT_NEAR(rad_to_deg(e.beta_rad), -45.0, 1e-9);
  EXPECT_EQ(e.raw, Situation::UNKNOWN);

  // Body facing −y: back to the robot.
  srm.on_bodies(body_at_origin(0ns, -90.0));
  e = srm.estimate(0ns);
  EXPECT_NEAR(std::abs(rad_to_deg(e.theta_rad)), 180.0, 1e-9);
  srm.on_bodies(body_at_origin(0ns, 0.0));
  e = srm.estimate(0ns);
  EXPECT_NEAR(rad_to_deg(e.theta_rad), -90.0, 1e-9);
}

// Feeds `frames` frames at 30 Hz of one head yaw and returns the last estimate.
SituationEstimate feed(Srm& srm, Nanos& t, int frames, double yaw_deg, bool visible = true) {
  SituationEstimate e;
  for (int i = 0; i < frames; ++i) {
    t += 33ms;
    srm.on_bodies(body_at_origin(t, 90.0));
    HeadObservation h = head_at_origin(t, yaw_deg);
    h.visible = visible;
    srm.on_head(h);
    e = srm.estimate(t);
  }
  return e;
}

TEST(SrmDebounce, ThirtyFramesNotTwentyNine) {
  Srm srm(robot_at_0_1());
  Nanos t{0};
  SituationEstimate e = feed(srm, t, 29, 90.0);
  EXPECT_EQ(e.raw, Situation::CFOV);
  EXPECT_EQ(e.recognised, Situation::UNKNOWN);
  EXPECT_FALSE(srm.recognised_changed());
  e = feed(srm, t, 1, 90.0);
  EXPECT_EQ(e.recognised, Situation::CFOV);
  EXPECT_TRUE(srm.recognised_changed());
  e = feed(srm, t, 1, 90.0);
  EXPECT_FALSE(srm.recognised_changed());

  // 29 NPFOV frames, one CFOV frame in between, 29 more: the count restarts, CFOV stands.
  e = feed(srm, t, 29, 90.0 + 40.0);
  e = feed(srm, t, 1, 90.0);
  e = feed(srm, t, 29, 90.0 + 40.0);
  EXPECT_EQ(e.raw, Situation::NPFOV);
  EXPECT_EQ(e.recognised, Situation::CFOV);
  e = feed(srm, t, 1, 90.0 + 40.0);
  EXPECT_EQ(e.recognised, Situation::NPFOV);
}

TEST(SrmDebounce, ConfigurableFrameCount) {
  SrmParams p = robot_at_0_1();
  p.debounce_frames = 3;
  Srm srm(p);
  Nanos t{0};
  EXPECT_EQ(feed(srm, t, 2, 90.0).recognised, Situation::UNKNOWN);
  EXPECT_EQ(feed(srm, t, 1, 90.0).recognised, Situation::CFOV);
}

TEST(SrmDebounce, HeadLostBecomesOfov) {
  Srm srm(robot_at_0_1());
  Nanos t{0};
  feed(srm, t, 30, 90.0);
  SituationEstimate e = feed(srm, t, 29, 90.0, /*visible=*/false);
  EXPECT_EQ(e.raw, Situation::OFOV);
  EXPECT_EQ(e.recognised, Situation::CFOV);
  EXPECT_TRUE(std::isnan(e.alpha_rad));
  e = feed(srm, t, 1, 90.0, false);
  EXPECT_EQ(e.recognised, Situation::OFOV);
}

TEST(SrmDebounce, BackFacingBodyIsOfov) {
  Srm srm(robot_at_0_1());
  Nanos t{0};
  SituationEstimate e;
  for (int i = 0; i < 30; ++i) {
    t += 33ms;
    srm.on_bodies(body_at_origin(t, -90.0));   // back to the robot
    srm.on_head(head_at_origin(t, -90.0));     // looking away, still tracked
    e = srm.estimate(t);
  }
  EXPECT_EQ(e.raw, Situation::OFOV);
  EXPECT_EQ(e.recognised, Situation::OFOV);
}

TEST(SrmDebounce, SteepPitchIsUnknown) {
  Srm srm(robot_at_0_1());
  Nanos t{0};
  feed(srm, t, 30, 90.0);
  SituationEstimate e;
  for (int i = 0; i < 30; ++i) {
    t += 33ms;
    srm.on_bodies(body_at_origin(t, 90.0));
    srm.on_head(head_at_origin(t, 90.0, 10.1));
    e = srm.estimate(t);
  }
  EXPECT_EQ(e.recognised, Situation::UNKNOWN);
}

TEST(SrmStale, OldHeadIsNotVisibleOldBodyIsNoPerson) {
  Srm srm(robot_at_0_1());  // timeouts 0.5 s
  srm.on_bodies(body_at_origin(1000ms, 90.0));
  srm.on_head(head_at_origin(0ms, 90.0));
  SituationEstimate e = srm.estimate(1000ms);  // head 1 s old
  EXPECT_EQ(e.raw, Situation::OFOV);
  e = srm.estimate(1500ms);  // body exactly at the timeout: still fresh
  EXPECT_EQ(e.raw, Situation::OFOV);
  EXPECT_TRUE(srm.has_target());
  e = srm.estimate(1501ms);
  EXPECT_EQ(e.raw, Situation::UNKNOWN);
  EXPECT_FALSE(srm.has_target());
  EXPECT_TRUE(std::isnan(e.theta_rad));
}

TEST(SrmTarget, KeepsItsTargetAcrossBodySets) {
  Srm srm(robot_at_0_1());
  BodySet b = body_at_origin(0ns, 90.0, 3);
  b.count = 2;
  b.bodies[1] = b.bodies[0];
  b.bodies[1].id = 4;
  b.bodies[1].confidence = 0.5;
  srm.on_bodies(b);
  srm.estimate(0ns);
  EXPECT_EQ(srm.target_id(), 3u);
  b.bodies[1].confidence = 0.99;  // the other person becomes more confident: no switch
  srm.on_bodies(b);
  srm.estimate(0ns);
  EXPECT_EQ(srm.target_id(), 3u);
}

TEST(SituationRecord, WrittenOnChangeOnly) {
  test_support::MemorySink sink;
  SituationRecorder rec;
  SituationEstimate e;
  e.stamp = 2s;
  e.recognised = Situation::UNKNOWN;
  EXPECT_FALSE(rec.observe(e, sink));
  e.recognised = Situation::NPFOV;
  e.alpha_rad = deg_to_rad(-40.0);
  e.beta_rad = deg_to_rad(2.0);
  e.theta_rad = std::nan("");
  EXPECT_TRUE(rec.observe(e, sink));
  EXPECT_FALSE(rec.observe(e, sink));
  ASSERT_EQ(sink.lines.size(), 1u);
  const auto j = nlohmann::json::parse(sink.lines[0]);
  EXPECT_EQ(j["type"], "situation");
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 2.0);
  EXPECT_EQ(j["situation"], "NPFOV");
  EXPECT_NEAR(j["alpha_deg"].get<double>(), -40.0, 1e-9);
  EXPECT_NEAR(j["beta_deg"].get<double>(), 2.0, 1e-9);
  EXPECT_TRUE(j["theta_deg"].is_null());
}

}  // namespace
}  // namespace eyecontact
