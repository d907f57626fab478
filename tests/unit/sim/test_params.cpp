// One source for every parameter: each module's params take the defaults of the config they
// mirror (core/config.hpp), and from_config() is the one mapping. A default written twice drifts
// (the FSM's and the SRM's robot head once sat at {1.5, 1.0} while the config said
// {0.79, 1.13}); these tests fail on the first such copy.

#include <gtest/gtest.h>

#include "eyecontact/behaviour/fsm.hpp"
#include "eyecontact/behaviour/motion_plan.hpp"
#include "eyecontact/behaviour/srm.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/sim/participant.hpp"
#include "eyecontact/sim/room.hpp"
#include "eyecontact/sim/sensors.hpp"
#include "eyecontact/tracking/body_tracker_params.hpp"

namespace eyecontact {
namespace {

TEST(Params, DefaultsAreTheConfigsDefaults) {
  const Config c;
  EXPECT_TRUE(FsmParams{} == FsmParams::from_config(c));
  EXPECT_TRUE(SrmParams{} == SrmParams::from_config(c));
  EXPECT_TRUE(MotionPlanParams{} == MotionPlanParams::from_config(c));
  EXPECT_TRUE(BodyTrackerParams{} == BodyTrackerParams::from_config(c));
  EXPECT_TRUE(sim::SimRoomParams{} == sim::SimRoomParams::from_config(c));
  EXPECT_TRUE(sim::HeadSensorParams{} == sim::HeadSensorParams::from_config(c));
  EXPECT_TRUE(sim::FdmModelParams{} == sim::FdmModelParams::from_config(c));
  EXPECT_TRUE(sim::LaserSceneParams{} == sim::LaserSceneParams::from_config(c));
  // The robot head the FSM aims from and the SRM measures to is the config's.
  EXPECT_TRUE(FsmParams{}.robot_head == c.frames.robot_head);
  EXPECT_TRUE(SrmParams{}.robot_head == c.frames.robot_head);
}

// Every key a module reads reaches it: a config with each mirrored key changed gives params
// that differ from the defaults in exactly those fields.
TEST(Params, FromConfigReadsEveryMirroredKey) {
  Config c;
  c.session.observe_s = 12.0;
  c.behaviour.response_wait_s = 3.0;
  c.behaviour.action_timeout_s = 6.0;
  c.behaviour.ht_speed_rad_s = 1.0;
  c.behaviour.hs_amplitude_rad = 0.4;
  c.behaviour.hs_speed_rad_s = 3.0;
  c.behaviour.away_speed_rad_s = 1.5;
  c.behaviour.rest_pan_rad = 0.2;
  c.behaviour.arrive_tolerance_rad = 0.03;
  c.behaviour.gaze_end_timeout_s = 7.0;
  c.output.eyes.blink_duration_s = 2.0;
  c.output.speech.text = "hello";
  c.frames.robot_head = {0.5, 0.6, 1.0};
  c.frames.robot_head_height_m = 1.4;
  const FsmParams f = FsmParams::from_config(c);
  EXPECT_EQ(f.observe_s, 12.0);
  EXPECT_EQ(f.response_wait_s, 3.0);
  EXPECT_EQ(f.action_timeout_s, 6.0);
  EXPECT_EQ(f.ht_speed_rad_s, 1.0);
  EXPECT_EQ(f.hs_amplitude_rad, 0.4);
  EXPECT_EQ(f.hs_speed_rad_s, 3.0);
  EXPECT_EQ(f.away_speed_rad_s, 1.5);
  EXPECT_EQ(f.rest_pan_rad, 0.2);
  EXPECT_EQ(f.gaze_end_timeout_s, 7.0);
  EXPECT_EQ(f.blink_s, 2.0);
  EXPECT_EQ(f.reference_term, "hello");
  EXPECT_TRUE(f.robot_head == c.frames.robot_head);
  // Table 1's limits are not config: nothing moves them.
  EXPECT_EQ(f.pan_max_rad, kTable1PanMaxRad);
  EXPECT_EQ(MotionPlanParams::from_config(c).arrive_tolerance_rad, 0.03);

  c.srm.cfov_alpha_max_rad = 0.1;
  c.srm.debounce_frames = 9;
  c.srm.head_timeout_s = 0.7;
  const SrmParams s = SrmParams::from_config(c);
  EXPECT_EQ(s.cfov_alpha_max_rad, 0.1);
  EXPECT_EQ(s.debounce_frames, 9);
  EXPECT_EQ(s.head_timeout_s, 0.7);
  EXPECT_EQ(s.robot_head_height_m, 1.4);
  // The simulated room classifies with the daemon's thresholds.
  EXPECT_TRUE(sim::SimRoomParams::from_config(c).srm == s);

  c.body.particles = 123;
  c.body.sigma_d_m = 0.05;
  c.body.shoulder_semi_axis_m = 0.2;
  c.frames.laser = {0.1, 0.2, 0.3};
  c.sim.seed = 99;
  const BodyTrackerParams b = BodyTrackerParams::from_config(c);
  EXPECT_EQ(b.particles, 123);
  EXPECT_DOUBLE_EQ(b.sigma_d_m2, 0.0025);
  EXPECT_EQ(b.shoulder_semi_axis_m, 0.2);
  EXPECT_TRUE(b.laser_pose == c.frames.laser);
  EXPECT_EQ(b.seed, 99u);
  // The laser scene draws the body the tracker models.
  EXPECT_EQ(sim::LaserSceneParams::from_config(c).shoulder_semi_axis_m, 0.2);
}

}  // namespace
}  // namespace eyecontact
