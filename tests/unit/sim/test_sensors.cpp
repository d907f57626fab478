// The virtual world's sensors: head tracker noise and range, the FDM's frontal face, and the
// laser scene's ellipse in the laser frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/sim/sensors.hpp"
#include "unit/sim/sim_support.hpp"

namespace eyecontact::sim {
namespace {

using test::kDt;
using test::sim_config;

// A participant state with the head at the seat, turned `yaw_to_camera_deg` away from the
// camera's line of sight.
ParticipantState head_turned(const SimRoom& room, double yaw_to_camera_deg) {
  ParticipantState s;
  s.body = room.params().seat;
  const Eigen::Vector3d head = room.seated_head_position();
  s.head_x_m = head.x();
  s.head_y_m = head.y();
  s.head_z_m = head.z();
  s.head_yaw_rad = wrap_angle(SimRoom::direction(head, room.camera_position()).yaw_rad +
                              deg_to_rad(yaw_to_camera_deg));
  s.head_pitch_rad = deg_to_rad(2.0);
  return s;
}

struct ErrorStats {
  double yaw_sd_deg = 0, pitch_sd_deg = 0, roll_sd_deg = 0, yaw_mean_deg = 0, pos_sd_m = 0;
  double lag1_corr = 0;
};

ErrorStats measure(const SimRoom& room, const HeadSensorParams& p, int frames) {
  HeadSensor sensor(room, p);
  const ParticipantState truth = head_turned(room, 20.0);
  double sy = 0, syy = 0, sp = 0, sr = 0, sx = 0, prev = 0, sxy = 0;
  for (int i = 0; i < frames; ++i) {
    const HeadObservation o = sensor.observe(truth, from_seconds(i * kDt), kDt);
    EXPECT_TRUE(o.visible);
    const double ey = rad_to_deg(angle_diff(o.yaw_rad, truth.head_yaw_rad));
    sy += ey;
    syy += ey * ey;
    if (i > 0) sxy += ey * prev;
    prev = ey;
    sp += std::pow(rad_to_deg(o.pitch_rad - truth.head_pitch_rad), 2);
    sr += std::pow(rad_to_deg(o.roll_rad), 2);
    sx += std::pow(o.x_m - truth.head_x_m, 2);
  }
  ErrorStats s;
  s.yaw_mean_deg = sy / frames;
  s.yaw_sd_deg = std::sqrt(syy / frames - s.yaw_mean_deg * s.yaw_mean_deg);
  s.pitch_sd_deg = std::sqrt(sp / frames);
  s.roll_sd_deg = std::sqrt(sr / frames);
  s.pos_sd_m = std::sqrt(sx / frames);
  s.lag1_corr = (sxy / (frames - 1)) / (syy / frames);
  return s;
}

TEST(HeadSensor, ErrorsAreAboutThreeDegrees) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  HeadSensorParams p = HeadSensorParams::from_config(c);
  const ErrorStats drift = measure(room, p, 200000);  // ≈ 1.8 h at 30 Hz
  p.noise_correlation_s = 0.0;
  const ErrorStats white = measure(room, p, 100000);
  std::printf("[ measure ] head tracker error σ: yaw %.3f°, pitch %.3f°, roll %.3f°, "
              "position %.4f m, lag-1 correlation %.3f (τ = %.2f s); white: yaw %.3f°, %.3f\n",
              drift.yaw_sd_deg, drift.pitch_sd_deg, drift.roll_sd_deg, drift.pos_sd_m,
              drift.lag1_corr, c.sim.head_tracker.noise_correlation_s, white.yaw_sd_deg,
              white.lag1_corr);
  for (double sd : {drift.yaw_sd_deg, drift.pitch_sd_deg, drift.roll_sd_deg, white.yaw_sd_deg})
    EXPECT_NEAR(sd, 3.0, 0.1);
  EXPECT_NEAR(drift.yaw_mean_deg, 0.0, 0.1);
  EXPECT_NEAR(drift.pos_sd_m, 0.01, 0.001);
  // The configured correlation time: ρ = exp(−dt/τ) between frames; white noise: none.
  EXPECT_NEAR(drift.lag1_corr, std::exp(-kDt / c.sim.head_tracker.noise_correlation_s), 0.01);
  EXPECT_NEAR(white.lag1_corr, 0.0, 0.02);
}

TEST(HeadSensor, LosesTheHeadBeyondNinetyDegrees) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  HeadSensor sensor(room, HeadSensorParams::from_config(c));
  for (double yaw : {0.0, 45.0, -45.0, 89.5, -89.5}) {
    const HeadObservation o = sensor.observe(head_turned(room, yaw), Nanos{0}, kDt);
    EXPECT_TRUE(o.visible) << yaw;
    EXPECT_GT(o.confidence, 0.45) << yaw;
    EXPECT_NEAR(o.z_m, c.sim.participant.eye_height_m, 0.06);
  }
  for (double yaw : {90.5, -90.5, 135.0, 180.0}) {
    const HeadObservation o = sensor.observe(head_turned(room, yaw), Nanos{0}, kDt);
    EXPECT_FALSE(o.visible) << yaw;
    EXPECT_EQ(o.confidence, 0.0);
  }
  // The observation is stamped as asked (the caller's session clock).
  EXPECT_EQ(sensor.observe(head_turned(room, 0.0), Nanos{123}, kDt).stamp, Nanos{123});
}

TEST(HeadSensor, SameSeedSameNoise) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  HeadSensor a(room, HeadSensorParams::from_config(c)), b(room, HeadSensorParams::from_config(c));
  const ParticipantState truth = head_turned(room, 10.0);
  for (int i = 0; i < 100; ++i) {
    const HeadObservation oa = a.observe(truth, Nanos{i}, kDt), ob = b.observe(truth, Nanos{i}, kDt);
    ASSERT_EQ(oa.yaw_rad, ob.yaw_rad);
    ASSERT_EQ(oa.x_m, ob.x_m);
  }
}

TEST(FdmModel, FrontalFaceOnlyWhenTheRobotFacesAGazingParticipant) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  const FdmModel fdm(room, FdmModelParams::from_config(c));
  ParticipantParams pp = ParticipantParams::from_config(c);
  pp.situation = Situation::NPFOV;
  VirtualParticipant vp(room, pp);
  const Eigen::Vector3d head = room.seated_head_position();
  const double face_pan = angle_diff(SimRoom::direction(room.robot_head_position(), head).yaw_rad,
                                     c.frames.robot_head.yaw_rad);
  // Viewing paintings: never a frontal face, wherever the robot looks.
  EXPECT_FALSE(fdm.frontal_face(vp.state(), face_pan));
  // Respond to HS (p = 0.5 in NPFOV: try a few seeds) and gaze.
  bool gazing = false;
  for (std::uint64_t seed = 1; seed < 40 && !gazing; ++seed) {
    pp.seed = seed;
    VirtualParticipant trial(room, pp);
    ParticipantInput in;
    in.set(Action::HS, true);
    for (int i = 0; i < 120 && !gazing; ++i) {
      const ParticipantState& st = trial.step(in, kDt);
      if (!st.looking_at_robot) {
        EXPECT_FALSE(fdm.frontal_face(st, face_pan));
        continue;
      }
      gazing = true;
      EXPECT_TRUE(fdm.frontal_face(st, face_pan));
      // Half the forehead camera's 60° view away: still seen; beyond: not.
      EXPECT_TRUE(fdm.frontal_face(st, face_pan + deg_to_rad(25.0)));
      EXPECT_FALSE(fdm.frontal_face(st, face_pan + deg_to_rad(35.0)));
      EXPECT_FALSE(fdm.frontal_face(st, 0.0));  // rest direction: looks away (§6.2)
    }
  }
  EXPECT_TRUE(gazing);
}

TEST(LaserScene, TheParticipantEllipseIsInTheLaserFrame) {
  const Config c = sim_config();
  LaserSceneParams p = LaserSceneParams::from_config(c);
  p.laser = {0.3, -0.4, deg_to_rad(25.0)};  // a laser that is not at the room's origin
  ParticipantState s;
  s.body = {1.2, 0.0, deg_to_rad(170.0)};
  const scip::SceneEllipse e = participant_ellipse(s, p);
  // Back to the room frame: the body centre, and the shoulder axis 90° from the facing.
  const Eigen::Vector2d room = p.laser.to_parent({e.x_m, e.y_m});
  EXPECT_NEAR(room.x(), 1.2, 1e-12);
  EXPECT_NEAR(room.y(), 0.0, 1e-12);
  EXPECT_NEAR(angle_diff(p.laser.heading_to_parent(e.theta_rad), s.body.yaw_rad + kPi / 2), 0.0,
              1e-12);
  EXPECT_EQ(e.a_m, c.body.shoulder_semi_axis_m);
  EXPECT_EQ(e.b_m, c.body.depth_semi_axis_m);

  // The emulated laser sees it: a ray toward the centre hits the chest near |centre| − b (the
  // body nearly faces the laser), and rays beside the shoulders miss it.
  std::array<scip::SceneEllipse, 2> people{};
  const std::size_t n = scene_people(s, p, people);
  ASSERT_EQ(n, 1u);
  scip::RoomSceneConfig rc;
  rc.width_m = 20.0;
  rc.depth_m = 20.0;
  rc.laser_to_back_wall_m = 10.0;
  scip::RoomScene scene(rc);
  scene.set_ellipses(std::span(people.data(), n));
  const double bearing = std::atan2(e.y_m, e.x_m), dist = std::hypot(e.x_m, e.y_m);
  EXPECT_NEAR(scene.range_m(bearing), dist - e.b_m, 0.02);
  EXPECT_GT(scene.range_m(bearing + std::atan2(0.4, dist)), dist + 1.0);  // the wall behind
  EXPECT_EQ(scene_people(s, p, std::span<scip::SceneEllipse>{}), 0u);
}

}  // namespace
}  // namespace eyecontact::sim
