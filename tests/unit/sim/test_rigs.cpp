// The three rigs behind the one interface a session sees (runtime/rig.hpp): each gives the
// pipeline its sources and sinks, the devices' health, a line for the log, the PTU as it came
// up and its RunMode, and each stops cleanly. The session code (run_session) holds a Rig& only.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/runtime/robot_rig.hpp"
#include "eyecontact/sim/emulated_rig.hpp"
#include "eyecontact/sim/lockstep_rig.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

Config lab_config() {
  Config c;
  c.sim.homing_s = 0.2;
  c.devices.capture = false;
  return c;
}

// What every rig owes a session.
void expect_a_world(Rig& rig, bool laser, bool ptu, bool head) {
  const RunMode m = rig.mode();
  ASSERT_NE(m.session_clock, nullptr);
  const Components k = rig.components();
  EXPECT_EQ(k.laser != nullptr, laser);
  EXPECT_EQ(k.ptu != nullptr, ptu);
  EXPECT_EQ(k.head != nullptr, head);
  EXPECT_EQ(k.body_tracker, nullptr) << "the body tracker is the session's, not the rig's";
  EXPECT_EQ(k.srm, nullptr);
  const auto h = rig.health();
  EXPECT_EQ(h[static_cast<std::size_t>(WatchedDevice::kLaser)] != nullptr, laser);
  EXPECT_EQ(h[static_cast<std::size_t>(WatchedDevice::kPtu)] != nullptr, ptu);
  EXPECT_FALSE(rig.describe().empty());
}

TEST(Rigs, TheRobotsRigWithNoDevicesIsAnEmptyRealTimeWorld) {
  test_support::TempDir dir;
  Config c;
  c.devices.laser.port = "none";
  c.devices.ptu.port = "none";
  c.vision.source = HeadInput::kNone;
  SteadyClock clock;
  RobotRig robot(c, dir.path(), clock);
  Rig& rig = robot;
  expect_a_world(rig, false, false, false);
  const RunMode m = rig.mode();
  EXPECT_FALSE(m.lockstep);
  EXPECT_FALSE(m.simulated);
  EXPECT_TRUE(m.realtime_requests && m.eyes && m.speech_in_real_time && m.wall_time_in_record);
  EXPECT_FALSE(rig.bring_up_ptu(10ms));
  EXPECT_EQ(rig.ptu_driver(), nullptr);
  EXPECT_EQ(rig.describe(), "laser none, PTU none, no head input, no FDM");
  EXPECT_TRUE(rig.vision_models().empty());
  rig.stop();
  rig.stop();  // idempotent
}

TEST(Rigs, TheEmulatedLabRunsTheDriversOnPtysInRealTime) {
  test_support::TempDir dir;
  SteadyClock clock;
  EmulatedRig lab(lab_config(), dir.path(), clock);
  Rig& rig = lab;
  expect_a_world(rig, true, true, true);
  const RunMode m = rig.mode();
  EXPECT_FALSE(m.lockstep);
  EXPECT_TRUE(m.simulated);
  EXPECT_FALSE(m.record_waits_when_full);
  EXPECT_NE(rig.describe().find("laser.pty (emulated URG-04LX)"), std::string::npos)
      << rig.describe();
  EXPECT_TRUE(rig.bring_up_ptu(5s)) << "the emulated PTU-D46 homes in 0.2 s";
  ASSERT_NE(rig.ptu_driver(), nullptr);
  EXPECT_TRUE(rig.ptu_driver()->connected());
  EXPECT_TRUE(rig.vision_models().empty());
  rig.stop();
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/ptu.pty")) << "the emulators are gone";
}

TEST(Rigs, TheLockstepLabRunsOnItsOwnVirtualClock) {
  test_support::TempDir dir;
  LockstepRig lab(lab_config(), dir.path());
  Rig& rig = lab;
  expect_a_world(rig, true, true, true);
  const RunMode m = rig.mode();
  EXPECT_TRUE(m.lockstep);
  EXPECT_TRUE(m.simulated);
  EXPECT_TRUE(m.session_clock->is_virtual());
  EXPECT_TRUE(m.record_waits_when_full);
  EXPECT_FALSE(m.realtime_requests || m.eyes || m.speech_in_real_time || m.wall_time_in_record);
  EXPECT_NE(rig.describe().find("in-process PTU-D46 model"), std::string::npos) << rig.describe();
  // The PTU comes up on its device clock: the session clock has not moved.
  const Nanos before = m.session_clock->now();
  EXPECT_TRUE(rig.bring_up_ptu(5s));
  EXPECT_EQ(m.session_clock->now(), before);
  ASSERT_NE(rig.ptu_driver(), nullptr);
  EXPECT_TRUE(rig.ptu_driver()->connected());
  rig.stop();
}

}  // namespace
}  // namespace eyecontact
