// The two operator commands end to end: `eyecontact emulate urg` as a child process and
// `eyecontact probe laser --json` talking to it through the pty symlink.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <thread>

#include "test_support/process.hpp"
#include "test_support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using eyecontact::test_support::Process;

const std::string kEyecontact = EYECONTACT_PATH;

// Runs `eyecontact ARGS > out_file` through /bin/sh: Process keeps only the first ~12 kB of what a
// child writes right before it exits (it reads 4 kB per poll), and a probe's JSON is larger.
std::vector<std::string> to_file(const std::string& out_file, std::vector<std::string> args) {
  std::vector<std::string> sh = {"-c", "exec \"$0\" \"$@\" > '" + out_file + "'", kEyecontact};
  sh.insert(sh.end(), args.begin(), args.end());
  return sh;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

bool wait_for_symlink(const std::string& path, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::is_symlink(path)) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// `eyecontact emulate urg EMU_FLAGS` on a fresh link, then `probe laser --scans N --json` on it:
// the probe's JSON (the emulator ends with SIGTERM and exit 0).
nlohmann::json probe_an_emulator(const std::vector<std::string>& emu_flags, int scans) {
  eyecontact::test_support::TempDir dir;
  const std::string link = dir.path() + "/laser";
  std::vector<std::string> emu_args = {"emulate", "urg", "--link", link};
  emu_args.insert(emu_args.end(), emu_flags.begin(), emu_flags.end());
  Process emu(kEyecontact, emu_args);
  EXPECT_TRUE(wait_for_symlink(link, 60s));
  const std::string out = dir.path() + "/probe.json";
  Process probe("/bin/sh", to_file(out, {"probe", "laser", "--port", link, "--scans",
                                         std::to_string(scans), "--json"}));
  EXPECT_EQ(probe.wait_exit(15s), 0) << probe.err();
  nlohmann::json j = nlohmann::json::parse(slurp(out), nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << slurp(out);
  emu.signal(SIGTERM);
  EXPECT_EQ(emu.wait_exit(5s), 0);
  return j;
}

TEST(UrgCli, ProbeReadsTheEmulatorAsJson) {
  eyecontact::test_support::TempDir dir;
  const std::string link = dir.path() + "/laser";
  // A body straight ahead: its b axis (0.15 m) faces the laser, so the front step sees 1.35 m
  // (with the default range noise: σ = 0.5 % of 1.35 m ≈ 7 mm).
  Process emu(kEyecontact, {"emulate", "urg", "--link", link, "--ellipse", "1.5,0,90,0.25,0.15"});
  ASSERT_TRUE(wait_for_symlink(link, 60s));
  const std::string out = dir.path() + "/probe.json";
  Process probe("/bin/sh",
                to_file(out, {"probe", "laser", "--port", link, "--scans", "3", "--json"}));
  ASSERT_EQ(probe.wait_exit(15s), 0) << probe.err();
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(slurp(out))) << slurp(out);
  EXPECT_NE(j["model"].get<std::string>().find("URG-04LX"), std::string::npos);
  EXPECT_EQ(j["serial"], "H0614967");
  EXPECT_EQ(j["firmware"], "3.1.00(18/Jan./2007)");
  EXPECT_EQ(j["dmin_mm"], 20);
  EXPECT_EQ(j["dmax_mm"], 5600);
  EXPECT_EQ(j["ares"], 1024);
  EXPECT_EQ(j["amin"], 44);
  EXPECT_EQ(j["amax"], 725);
  EXPECT_EQ(j["afrt"], 384);
  EXPECT_EQ(j["scan_rpm"], 600);
  ASSERT_EQ(j["scans"].size(), 3u);
  std::int64_t prev = -1;
  for (const auto& s : j["scans"]) {
    ASSERT_EQ(s["ranges_mm"].size(), 682u);
    const int front = s["ranges_mm"][384 - 44].get<int>();
    EXPECT_NEAR(front, 1350, 35);  // 5σ
    EXPECT_GT(s["timestamp_ms"].get<std::int64_t>(), prev);
    prev = s["timestamp_ms"].get<std::int64_t>();
  }
  ASSERT_TRUE(j["errors"].is_object());
  EXPECT_EQ(j["errors"]["dropped_bad_sum"], 0);
  EXPECT_EQ(j["scip11_switched"], true);  // the emulator boots in SCIP 1.1 by default
  emu.signal(SIGINT);
  EXPECT_EQ(emu.wait_exit(5s), 0) << emu.err();
  EXPECT_NE(emu.out().find(link), std::string::npos) << emu.out();
  EXPECT_FALSE(std::filesystem::exists(link));  // the handler removed the symlink
}

TEST(UrgCli, ProbeSurvivesAFaultyEmulator) {
  const nlohmann::json j = probe_an_emulator(
      {"--boot-scip2", "--bad-sum-every", "2", "--garbage-prob", "0.2", "--seed", "3"}, 4);
  EXPECT_EQ(j["scans"].size(), 4u);
  EXPECT_GT(j["errors"]["dropped_bad_sum"].get<int>(), 0);
}

TEST(UrgCli, HelpSaysTheEmulatorBootsInScip11) {
  Process help(kEyecontact, {"emulate", "urg", "--help"});
  ASSERT_EQ(help.wait_exit(10s), 0);
  EXPECT_NE(help.out().find("boots in SCIP 1.1"), std::string::npos) << help.out();
  EXPECT_EQ(help.out().find("(SCIP 2.0)"), std::string::npos) << help.out();
  EXPECT_NE(help.out().find("--boot-scip2"), std::string::npos);
  EXPECT_NE(help.out().find("every Nth scan reply"), std::string::npos) << help.out();
  EXPECT_NE(help.out().find("--vv-extra-line"), std::string::npos) << help.out();
  // And it does boot in SCIP 1.1: the probe has to switch it.
  EXPECT_EQ(probe_an_emulator({}, 0)["scip11_switched"], true);
}

TEST(UrgCli, TheProbeSurvivesTheVvExtraLineQuirk) {
  const nlohmann::json j = probe_an_emulator({"--vv-extra-line"}, 3);
  EXPECT_EQ(j["scans"].size(), 3u);
  EXPECT_EQ(j["serial"], "H0614967");
  EXPECT_GE(j["errors"]["sum_warnings"].get<int>(), 1);
  EXPECT_EQ(j["errors"]["connect_failures"], 0);
}

TEST(UrgCli, ExitCodesForBadFlagsAndAMissingDevice) {
  Process no_port(kEyecontact, {"probe", "laser", "--scans", "1"});
  EXPECT_EQ(no_port.wait_exit(5s), 2);
  Process bad_ellipse(kEyecontact,
                      {"emulate", "urg", "--link", "/tmp/x-never", "--ellipse", "1,2"});
  EXPECT_EQ(bad_ellipse.wait_exit(5s), 2);
  eyecontact::test_support::TempDir dir;
  Process missing(kEyecontact, {"probe", "laser", "--port", dir.path() + "/none", "--json"});
  EXPECT_EQ(missing.wait_exit(10s), 1);
  EXPECT_NE(missing.err().find("No such file"), std::string::npos) << missing.err();
  EXPECT_TRUE(missing.out().empty());
}

}  // namespace
