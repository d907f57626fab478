#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eyecontact/console/snapshot.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact::console {
namespace {

TEST(ConsoleSnapshot, IsAPlainValueTheTickCanCopy) {
  static_assert(std::is_trivially_copyable_v<ConsoleSnapshot>);
  ShortName n;
  n.set("WAIT_RESPONSE");
  EXPECT_EQ(n.view(), "WAIT_RESPONSE");
  n.set(std::string(100, 'x'));  // cut to its capacity, never beyond
  EXPECT_EQ(n.view().size(), n.text.size());
}

TEST(ConsoleSnapshot, JsonCarriesDegreesMetresAndTheTargetFirst) {
  ConsoleSnapshot s;
  s.t_s = 12.3456;
  s.have_situation = true;
  s.situation.recognised = Situation::NPFOV;
  s.situation.raw = Situation::FPFOV;
  s.situation.alpha_rad = deg_to_rad(42.0);
  s.situation.beta_rad = deg_to_rad(-5.0);
  s.situation.theta_rad = deg_to_rad(170.0);
  s.fsm_state.set("ACT");
  s.action_running = true;
  s.action.set("HT");
  s.action_seq = 3;
  s.action_since_s = 61.5;
  s.have_bodies = true;
  s.bodies.count = 2;
  s.bodies.bodies[0] = BodyEstimate{7, Pose2{1.2, -0.1, deg_to_rad(180.0)}, 1.21, 0.9};
  s.bodies.bodies[1] = BodyEstimate{9, Pose2{2.0, 1.0, 0.0}, 2.2, 0.5};
  s.have_ptu = true;
  s.ptu.connected = true;
  s.ptu.pan_rad = deg_to_rad(-30.0);
  s.devices[0] = ConsoleDevice{true, false, 1, 2, 0};  // the laser: unplugged, twice
  s.overruns = 4;
  ConsolePoints p;
  p.count = 2;
  p.x_m[0] = 1.0F;
  p.y_m[1] = -2.5F;
  const auto j = nlohmann::json::parse(snapshot_json(s, &p));
  EXPECT_EQ(j["type"], "snapshot");
  EXPECT_DOUBLE_EQ(j["t_s"].get<double>(), 12.346);
  EXPECT_EQ(j["situation"]["situation"], "NPFOV");
  EXPECT_EQ(j["situation"]["raw"], "FPFOV");
  EXPECT_DOUBLE_EQ(j["situation"]["alpha_deg"].get<double>(), 42.0);
  EXPECT_DOUBLE_EQ(j["situation"]["beta_deg"].get<double>(), -5.0);
  EXPECT_EQ(j["fsm"]["state"], "ACT");
  EXPECT_EQ(j["action"]["action"], "HT");
  EXPECT_EQ(j["action"]["seq"], 3);
  ASSERT_EQ(j["bodies"].size(), 2u);
  EXPECT_EQ(j["bodies"][0]["id"], 7);
  EXPECT_TRUE(j["bodies"][0]["target"].get<bool>());
  EXPECT_FALSE(j["bodies"][1]["target"].get<bool>());
  EXPECT_DOUBLE_EQ(j["bodies"][0]["theta_deg"].get<double>(), 180.0);
  EXPECT_DOUBLE_EQ(j["ptu"]["pan_deg"].get<double>(), -30.0);
  EXPECT_FALSE(j["head"]["visible"].get<bool>());
  EXPECT_EQ(j["devices"]["laser"]["last_fault"], "unplugged");
  EXPECT_FALSE(j["devices"]["laser"]["up"].get<bool>());
  EXPECT_TRUE(j["devices"]["camera"].is_null());  // not configured
  EXPECT_EQ(j["loop"]["overruns"], 4);
  EXPECT_EQ(j["points"]["x_m"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["points"]["y_m"][1].get<double>(), -2.5);
  // Without a situation it is UNKNOWN with null angles; without an action, null.
  const auto empty = nlohmann::json::parse(snapshot_json(ConsoleSnapshot{}));
  EXPECT_EQ(empty["situation"]["situation"], "UNKNOWN");
  EXPECT_TRUE(empty["situation"]["alpha_deg"].is_null());
  EXPECT_TRUE(empty["action"].is_null());
  EXPECT_TRUE(empty["points"]["x_m"].empty());
}

TEST(ConsoleScene, PlacesThePaintingsAroundTheSeatInSimulationOnly) {
  Config c;
  const auto sim = nlohmann::json::parse(scene_json(scene_from_config(c, true, "S1", "M4")));
  EXPECT_EQ(sim["type"], "scene");
  EXPECT_EQ(sim["session"], "S1");
  ASSERT_EQ(sim["paintings"].size(), SimPaintingsConfig::kCount);
  for (const auto& p : sim["paintings"]) {
    const double dx = p["x_m"].get<double>() - c.sim.person.x_m;
    const double dy = p["y_m"].get<double>() - c.sim.person.y_m;
    EXPECT_NEAR(std::hypot(dx, dy), c.sim.paintings.distance_m, 2e-3);
  }
  EXPECT_DOUBLE_EQ(sim["fov_deg"]["npfov"].get<double>(), 70.0);
  EXPECT_DOUBLE_EQ(sim["robot_head"]["yaw_deg"].get<double>(), 180.0);
  const auto robot = nlohmann::json::parse(scene_json(scene_from_config(c, false, "R", "M1")));
  EXPECT_TRUE(robot["paintings"].empty());
  EXPECT_TRUE(robot["room"].is_null());
}

}  // namespace
}  // namespace eyecontact::console
