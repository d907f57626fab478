// BTM accuracy on the URG emulator's scenes: scans from the emulated sensor (RoomScene with the
// datasheet noise and mm quantisation, SCIP 2.0 MD blocks, the driver's codec), the scenarios of
// test_support/btm_scenarios.hpp over five seeds, at the default configuration (adaptive particle
// count). tests/bench/btm_accuracy prints the whole table of docs/tracking.md; this holds the
// tracker to its targets: θ RMS ≤ 4°, position RMS ≤ 2 cm, no identity switch, no person lost.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_support/btm_scenarios.hpp"

namespace eyecontact {
namespace {

void check(const char* part_of_name) {
  for (const test::BtmScenario& sc : test::btm_scenarios()) {
    if (sc.name.find(part_of_name) == std::string::npos) continue;
    const test::BtmErrors e = test::run_btm(sc, BodyTrackerParams{}, 5);
    std::printf("[ measured ] %-30s RMS position %5.1f mm (max %5.1f), RMS theta %4.1f deg "
                "(max %5.1f, bias %+.1f), %d samples, %.0f particles, %d id switches, %d missed\n",
                sc.name.c_str(), e.rms_pos_m * 1e3, e.max_pos_m * 1e3,
                rad_to_deg(e.rms_theta_rad), rad_to_deg(e.max_theta_rad),
                rad_to_deg(e.mean_theta_rad), e.samples, e.mean_particles, e.id_switches,
                e.missing);
    EXPECT_GT(e.samples, 100) << sc.name;
    EXPECT_EQ(e.missing, 0) << sc.name;
    EXPECT_EQ(e.id_switches, 0) << sc.name;
    EXPECT_LE(e.rms_pos_m, 0.02) << sc.name;
    EXPECT_LE(e.rms_theta_rad, deg_to_rad(4.0)) << sc.name;
    EXPECT_LT(e.max_theta_rad, deg_to_rad(30.0)) << sc.name;  // never a flip by 180°
    return;
  }
  ADD_FAILURE() << "no scenario " << part_of_name;
}

TEST(BtmScenarios, Standing) { check("standing"); }
TEST(BtmScenarios, SeatedTurning) { check("seated, turning"); }
TEST(BtmScenarios, SeatedTurnedTowardP1AsInTheSimulatedCfov) { check("CFOV"); }
TEST(BtmScenarios, WalkingSideOn) { check("walking side-on"); }
TEST(BtmScenarios, TurningThrough180AndBack) { check("turning 180 deg and back"); }
TEST(BtmScenarios, TurningRoundAndWalkingOff) { check("walking off"); }
TEST(BtmScenarios, Turning270) { check("turning 270"); }
TEST(BtmScenarios, TwoPeoplePassing) { check("two people passing"); }

}  // namespace
}  // namespace eyecontact
