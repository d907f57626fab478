// SimRoom: the experiment room's geometry and the painting groups of the four situations.
#include <gtest/gtest.h>

#include <vector>

#include "eyecontact/sim/room.hpp"
#include "unit/sim/sim_support.hpp"

namespace eyecontact::sim {
namespace {

using test::sim_config;

std::vector<int> numbers(const SimRoom& room, Situation s) {
  std::vector<int> out;
  for (std::size_t i : room.painting_group(s)) out.push_back(room.painting(i).number);
  return out;
}

TEST(SimRoom, DefaultLayoutGivesThePapersPaintingGroups) {
  // Paper §6.4(a): CFOV at P1, NPFOV at P2/P3, FPFOV at P4/P5, OFOV at P6 (P7 behind too).
  const SimRoom room(SimRoomParams::from_config(sim_config()));
  EXPECT_EQ(numbers(room, Situation::CFOV), (std::vector<int>{1}));
  EXPECT_EQ(numbers(room, Situation::NPFOV), (std::vector<int>{2, 3}));
  EXPECT_EQ(numbers(room, Situation::FPFOV), (std::vector<int>{4, 5}));
  EXPECT_EQ(numbers(room, Situation::OFOV), (std::vector<int>{6, 7}));
  EXPECT_TRUE(room.painting_group(Situation::UNKNOWN).empty());
  // Where MR is in the visual field agrees with what the SRM's rules say for every painting.
  for (const Painting& p : room.paintings()) EXPECT_EQ(p.field_of_view, p.situation) << p.number;
  // The paintings span close to 180° of the participant's view (§6.2).
  const double span = room.painting(6).bearing_rad - room.painting(0).bearing_rad;
  EXPECT_GT(rad_to_deg(span), 150.0);
  EXPECT_LE(rad_to_deg(span), 190.0);
}

TEST(SimRoom, AlphaBetaThetaFollowTheSrmConventions) {
  SimRoomParams p;
  p.seat = {0.0, 0.0, 0.0};
  p.eye_height_m = 1.2;
  p.robot_head = {0.0, 1.0, kPi};
  p.robot_head_height_m = 1.2;
  const SimRoom room(p);
  const Eigen::Vector3d head = room.seated_head_position();
  // srm.hpp: person at (0,0) looking +x, robot head at (0,1): α = −90°.
  EXPECT_NEAR(rad_to_deg(room.alpha_rad(head, 0.0)), -90.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(room.alpha_rad(head, kPi / 2)), 0.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(room.theta_rad({0.0, 0.0, kPi})), 90.0, 1e-9);
  EXPECT_NEAR(room.beta_rad(head, deg_to_rad(5.0)), deg_to_rad(5.0), 1e-12);
  // Field of view from α: the SRM's bands.
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(90.0 - 9.0)), Situation::CFOV);
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(90.0 - 11.0)), Situation::NPFOV);
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(90.0 + 69.0)), Situation::NPFOV);
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(90.0 - 71.0)), Situation::FPFOV);
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(90.0 - 89.0)), Situation::FPFOV);
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(90.0 - 91.0)), Situation::OFOV);
  EXPECT_EQ(room.field_of_view(head, deg_to_rad(-90.0)), Situation::OFOV);
}

TEST(SimRoom, TheBodyTurnsOnlyForWhatLiesBeyondTheHeadTurn) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  const double seat = c.sim.person.yaw_rad;
  // P3 (−10°) with the head alone; P6 (+75°) and P7 (+100°) need the body: 30° and 55°.
  EXPECT_NEAR(room.seat_relative(room.painting(2).posture.body_yaw_rad), 0.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(angle_diff(room.painting(5).posture.body_yaw_rad, seat)), 30.0, 1e-6);
  EXPECT_NEAR(rad_to_deg(angle_diff(room.painting(6).posture.body_yaw_rad, seat)), 55.0, 1e-6);
  EXPECT_NEAR(rad_to_deg(room.seat_relative(room.painting(6).posture.head_yaw_rad)), 100.0, 1e-6);
  // Paintings hang just above eye level: looking up a little.
  for (const Painting& p : room.paintings()) {
    EXPECT_GT(p.posture.head_pitch_rad, 0.0);
    EXPECT_LT(rad_to_deg(p.posture.head_pitch_rad), 5.0);
  }
}

TEST(SimRoom, TheCameraLosesTheHeadBeyondNinetyDegrees) {
  const SimRoom room(SimRoomParams::from_config(sim_config()));
  const Eigen::Vector3d head = room.seated_head_position();
  const double to_camera = SimRoom::direction(head, room.camera_position()).yaw_rad;
  EXPECT_TRUE(room.head_visible_to_camera(head, to_camera));
  EXPECT_TRUE(room.head_visible_to_camera(head, to_camera + deg_to_rad(89.0)));
  EXPECT_TRUE(room.head_visible_to_camera(head, to_camera - deg_to_rad(89.0)));
  EXPECT_FALSE(room.head_visible_to_camera(head, to_camera + deg_to_rad(91.0)));
  EXPECT_FALSE(room.head_visible_to_camera(head, to_camera - deg_to_rad(91.0)));
  // P7 at +100° from a seat that faces the camera: lost, so the SRM says OFOV without the body.
  EXPECT_FALSE(room.head_visible_to_camera(head, room.painting(6).posture.head_yaw_rad));
}

TEST(SimRoom, RobotFacesTheParticipantAtTheRightPan) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  const Eigen::Vector3d head = room.seated_head_position();
  const double toward = SimRoom::direction(room.robot_head_position(), head).yaw_rad;
  const double pan = angle_diff(toward, c.frames.robot_head.yaw_rad);
  // The PTU can reach it (Table 1: ±159°) and pan zero looks away from the person (§6.2).
  EXPECT_LT(std::abs(rad_to_deg(pan)), 159.0);
  EXPECT_GT(std::abs(rad_to_deg(pan)), 60.0);
  EXPECT_TRUE(room.robot_faces(head, room.robot_head_yaw_rad(pan), deg_to_rad(1.0)));
  EXPECT_FALSE(room.robot_faces(head, room.robot_head_yaw_rad(0.0), deg_to_rad(30.0)));
  EXPECT_FALSE(room.robot_faces(head, room.robot_head_yaw_rad(pan + deg_to_rad(31.0)),
                                deg_to_rad(30.0)));
}

TEST(SimRoom, PaintingsAndSeatComeFromTheConfig) {
  const std::string yaml =
      "sim:\n  person: {x_m: 2.0, y_m: 0.5, yaw_deg: 90}\n  paintings:\n    distance_m: 3\n"
      "    p1_deg: 10\n";
  const Config c = parse_config(yaml, "test");
  const SimRoom room(SimRoomParams::from_config(c));
  const Painting& p1 = room.painting(0);
  EXPECT_NEAR(p1.position_m.x(), 2.0 + 3.0 * std::cos(deg_to_rad(100.0)), 1e-9);
  EXPECT_NEAR(p1.position_m.y(), 0.5 + 3.0 * std::sin(deg_to_rad(100.0)), 1e-9);
  EXPECT_NEAR(p1.position_m.z(), c.sim.paintings.height_m, 1e-12);
  // The new keys survive the effective-config round trip.
  const Config back = parse_config(emit_config(c), "emitted");
  EXPECT_NEAR(back.sim.paintings.bearing_rad[0], deg_to_rad(10.0), 1e-9);
  EXPECT_NEAR(back.sim.response.probability[1][2], 0.83, 1e-12);
  EXPECT_NEAR(rad_to_deg(back.sim.head_tracker.noise_rad), 3.0, 1e-9);
  EXPECT_THROW(parse_config("sim:\n  response:\n    ht_cfov: 1.5\n", "test"), ConfigError);
  EXPECT_THROW(parse_config("sim:\n  participant:\n    dwell: 2\n", "test"), ConfigError);
}

TEST(SimRoom, BothShippedConfigsParse) {
  EXPECT_NO_THROW(load_config_file("config/eyecontact.yaml"));
  const Config c = load_config_file("config/sim.yaml");
  const Config defaults;
  // config/sim.yaml documents the defaults of the struct, it does not change them.
  for (std::size_t i = 0; i < SimPaintingsConfig::kCount; ++i)
    EXPECT_NEAR(c.sim.paintings.bearing_rad[i], defaults.sim.paintings.bearing_rad[i], 1e-12);
  EXPECT_NEAR(c.sim.static_head.y_m, defaults.sim.static_head.y_m, 1e-12);
}

}  // namespace
}  // namespace eyecontact::sim
