// `eyecontact emulate ptu` and `eyecontact probe ptu` as child processes over a real pty: the
// operator's bring-up path end to end, the JSON contract, and the refusal of an out-of-limits
// target (exit 1, no move on the wire).

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "eyecontact/core/clock.hpp"
#include "test_support/process.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;
using test_support::Process;

const std::string kEyecontact = EYECONTACT_PATH;

bool wait_for_path(const std::string& path, Nanos timeout) {
  SteadyClock clock;
  const Nanos end = clock.now() + timeout;
  while (clock.now() < end) {
    if (std::filesystem::is_symlink(path)) return true;
    clock.sleep_until(clock.now() + 20ms);
  }
  return false;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PtuCli, EmulateThenProbeJsonMoveAndRefusal) {
  test_support::TempDir dir;
  const std::string link = dir.path() + "/ptu";
  Process emu(kEyecontact, {"emulate", "ptu", "--link", link, "--banner", "--homing-s", "0.3"});
  ASSERT_TRUE(wait_for_path(link, 60s)) << emu.err();

  {
    Process probe(kEyecontact, {"probe", "ptu", "--port", link, "--json", "--startup-timeout", "10"});
    ASSERT_EQ(probe.wait_exit(20s), 0) << probe.err();
    const auto j = nlohmann::json::parse(probe.out());  // exactly one object
    EXPECT_NE(j.at("firmware").get<std::string>().find("Pan-Tilt Controller"), std::string::npos);
    EXPECT_DOUBLE_EQ(j.at("pan_resolution_arcsec").get<double>(), 185.1428);
    EXPECT_DOUBLE_EQ(j.at("tilt_resolution_arcsec").get<double>(), 185.1428);
    EXPECT_NEAR(j.at("pan_limits_deg")[0].get<double>(), -158.914, 0.01);
    EXPECT_NEAR(j.at("pan_limits_deg")[1].get<double>(), 158.914, 0.01);
    EXPECT_NEAR(j.at("tilt_limits_deg")[0].get<double>(), -46.646, 0.01);
    EXPECT_NEAR(j.at("tilt_limits_deg")[1].get<double>(), 31.063, 0.01);
    EXPECT_NEAR(j.at("pan_deg").get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(j.at("tilt_deg").get<double>(), 0.0, 1e-9);
  }
  {
    const std::string capture = dir.path() + "/refused.log";
    Process probe(kEyecontact, {"probe", "ptu", "--port", link, "--pan", "500", "--capture", capture});
    EXPECT_EQ(probe.wait_exit(20s), 1) << probe.err();
    EXPECT_NE(probe.err().find("outside"), std::string::npos) << probe.err();
    // The bring-up queries went out, but no position or speed was set.
    const std::string log = read_file(capture);
    EXPECT_NE(log.find(" pr tr pn px tn tx pl pu tl tu "), std::string::npos) << log;
    EXPECT_EQ(log.find(" ps"), std::string::npos) << log;
    int pp_queries = 0;
    for (std::size_t p = log.find("> pp"); p != std::string::npos; p = log.find("> pp", p + 2)) {
      EXPECT_EQ(log.compare(p, 5, "> pp "), 0) << "a pp with a value was sent: " << log.substr(p, 12);
      ++pp_queries;
    }
    EXPECT_GE(pp_queries, 1);  // the position was read, never set
  }
  {
    Process probe(kEyecontact, {"probe", "ptu", "--port", link, "--pan", "20", "--tilt", "-5",
                                "--speed", "120", "--json"});
    ASSERT_EQ(probe.wait_exit(20s), 0) << probe.err();
    const auto j = nlohmann::json::parse(probe.out());
    EXPECT_NEAR(j.at("pan_deg").get<double>(), 20.0, 0.03);
    EXPECT_NEAR(j.at("tilt_deg").get<double>(), -5.0, 0.03);
  }
  {
    Process probe(kEyecontact, {"probe", "ptu", "--port", link, "--baud", "12345"});
    EXPECT_EQ(probe.wait_exit(10s), 2);
  }
  emu.signal(SIGTERM);
  EXPECT_EQ(emu.wait_exit(5s), 0) << emu.err();
  EXPECT_FALSE(std::filesystem::exists(link) || std::filesystem::is_symlink(link));
  EXPECT_NE(emu.out().find(link), std::string::npos);
}

// The paper's unit (Table 1: 300°/s): a PTU-D46-17 in full step, and a slower one.
TEST(PtuCli, EmulateAFullStepUnitAndASlowOne) {
  test_support::TempDir dir;
  const std::string link = dir.path() + "/ptu";
  {
    Process emu(kEyecontact, {"emulate", "ptu", "--link", link, "--step-mode", "full"});
    ASSERT_TRUE(wait_for_path(link, 60s)) << emu.err();
    Process probe(kEyecontact, {"probe", "ptu", "--port", link, "--json", "--startup-timeout", "10"});
    ASSERT_EQ(probe.wait_exit(20s), 0) << probe.err();
    const auto j = nlohmann::json::parse(probe.out());
    EXPECT_NEAR(j.at("pan_resolution_arcsec").get<double>(), 370.2856, 1e-4);
    EXPECT_NEAR(j.at("pan_limits_deg")[1].get<double>(), 158.91, 0.01);  // 1545 positions
    EXPECT_NEAR(j.at("pan_speed_limits_deg_s")[1].get<double>(), 298.5, 0.1);
    EXPECT_NEAR(j.at("pan_base_speed_deg_s").get<double>(), 102.86, 0.01);
    EXPECT_NEAR(j.at("pan_accel_deg_s2").get<double>(), 205.71, 0.01);
  }
  {
    const std::string slow = dir.path() + "/slow-ptu";
    Process emu(kEyecontact, {"emulate", "ptu", "--link", slow, "--upper-speed-pos-s", "800"});
    ASSERT_TRUE(wait_for_path(slow, 60s)) << emu.err();
    Process probe(kEyecontact, {"probe", "ptu", "--port", slow, "--json", "--startup-timeout", "10"});
    ASSERT_EQ(probe.wait_exit(20s), 0) << probe.err();
    const auto j = nlohmann::json::parse(probe.out());
    EXPECT_NEAR(j.at("pan_resolution_arcsec").get<double>(), 185.1428, 1e-4);
    EXPECT_NEAR(j.at("pan_speed_limits_deg_s")[1].get<double>(), 800 * 185.1428 / 3600, 0.01);
    EXPECT_NEAR(j.at("pan_base_speed_deg_s").get<double>(), 800 * 185.1428 / 3600, 0.01);
  }
  Process bad(kEyecontact, {"emulate", "ptu", "--link", dir.path() + "/bad", "--step-mode", "eighth"});
  EXPECT_EQ(bad.wait_exit(10s), 2);
}

TEST(PtuCli, HelpDocumentsWhatHappensToInputWhileHoming) {
  Process help(kEyecontact, {"emulate", "ptu", "--help"});
  ASSERT_EQ(help.wait_exit(10s), 0);
  for (const char* s : {"While the unit homes", "dropped as it arrives", "never run afterwards",
                        "`R`", "!T!T!P!P*", "docs/protocols.md"})
    EXPECT_NE(help.out().find(s), std::string::npos) << s << "\n" << help.out();
}

TEST(PtuCli, ProbeOfAMissingPortFailsWithExit1) {
  test_support::TempDir dir;
  Process probe(kEyecontact, {"probe", "ptu", "--port", dir.path() + "/none", "--json",
                              "--startup-timeout", "0.5"});
  EXPECT_EQ(probe.wait_exit(10s), 1);
  const auto j = nlohmann::json::parse(probe.out());
  EXPECT_TRUE(j.contains("error"));
}

}  // namespace
}  // namespace eyecontact
