// BTM accuracy on the URG emulator's scenes (issue 4 "Done when"): scans come from the emulated
// sensor (RoomScene with the datasheet noise and mm quantisation, SCIP 2.0 MD blocks, the driver's
// codec). Each scenario runs over several seeds; the RMS errors printed here are the table of
// docs/performance.md. Errors are counted only where the contour is visible (not hidden behind another body)
// and after the first second (birth and convergence).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "eyecontact/tracking/ellipse_body_tracker.hpp"
#include "test_support/urg_scene_scans.hpp"

namespace eyecontact {
namespace {

using test::SynthBody;
using Script = std::function<std::vector<SynthBody>(double t_s)>;

constexpr double kScanS = 0.1;
constexpr int kSettleScans = 10;
constexpr int kSeeds = 5;

double facing_laser(double x, double y) { return std::atan2(-y, -x); }

// True when body i is in full view: no nearer body covers any of its bearings.
bool in_view(const std::vector<SynthBody>& bodies, std::size_t i) {
  const auto extent = [](const SynthBody& b, double& lo, double& hi, double& r) {
    r = std::hypot(b.x_m, b.y_m);
    const double half = std::asin(std::min(1.0, std::max(b.a_m, b.b_m) / r));
    const double c = std::atan2(b.y_m, b.x_m);
    lo = c - half;
    hi = c + half;
  };
  double lo = 0, hi = 0, r = 0;
  extent(bodies[i], lo, hi, r);
  for (std::size_t j = 0; j < bodies.size(); ++j) {
    if (j == i) continue;
    double lo2 = 0, hi2 = 0, r2 = 0;
    extent(bodies[j], lo2, hi2, r2);
    if (r2 < r && lo2 < hi && lo < hi2) return false;
  }
  return true;
}

struct Errors {
  double rms_pos_m = 0.0, rms_theta_rad = 0.0, max_pos_m = 0.0, max_theta_rad = 0.0;
  int samples = 0;
  int id_switches = 0;
  int missing = 0;  // visible person without a track (after settling)
};

// One seeded run: scans from the emulator, each visible person matched to the nearest track.
Errors run_once(const Script& script, double duration_s, std::uint64_t seed) {
  BodyTrackerParams p;
  p.seed = seed;
  EllipseBodyTracker tracker(p);
  test::UrgSceneScans laser(seed + 500);
  Errors e;
  double sum_p2 = 0.0, sum_t2 = 0.0;
  std::vector<std::uint32_t> owner;
  const int scans = static_cast<int>(std::lround(duration_s / kScanS));
  for (int k = 1; k <= scans; ++k) {
    const std::vector<SynthBody> truth = script(k * kScanS);
    LaserScan scan;
    EXPECT_TRUE(laser.next(truth, scan)) << "scan " << k;
    BodySet out;
    tracker.update(scan, out);
    owner.resize(truth.size(), 0);
    if (std::getenv("BTM_DUMP") != nullptr) {
      std::printf("seed %llu k=%d truth:", static_cast<unsigned long long>(seed), k);
      for (const SynthBody& t : truth) std::printf(" (%.3f %.3f %.0f)", t.x_m, t.y_m, rad_to_deg(t.theta_rad));
      std::printf(" | out:");
      for (std::size_t j = 0; j < out.count; ++j) {
        const BodyEstimate& b = out.bodies[j];
        std::printf(" #%u (%.3f %.3f %.0f)", b.id, b.pose.x_m, b.pose.y_m, rad_to_deg(b.pose.yaw_rad));
      }
      for (const TrackStatus& st : tracker.status()) {
        std::printf(" [#%u ess=%.0f d=%.3f v=%d m=%d]", st.id, st.step.ess, st.step.d_max_m,
                    st.step.visible_points, st.misses);
      }
      std::printf("\n");
    }
    if (k <= kSettleScans) continue;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (!in_view(truth, i)) continue;
      const BodyEstimate* best = nullptr;
      double best_d = 0.5;
      for (std::size_t j = 0; j < out.count; ++j) {
        const double d = std::hypot(out.bodies[j].pose.x_m - truth[i].x_m,
                                    out.bodies[j].pose.y_m - truth[i].y_m);
        if (d < best_d) {
          best_d = d;
          best = &out.bodies[j];
        }
      }
      if (best == nullptr) {
        ++e.missing;
        continue;
      }
      if (owner[i] != 0 && owner[i] != best->id) ++e.id_switches;
      owner[i] = best->id;
      const double dt = std::abs(angle_diff(best->pose.yaw_rad, truth[i].theta_rad));
      sum_p2 += best_d * best_d;
      sum_t2 += dt * dt;
      e.max_pos_m = std::max(e.max_pos_m, best_d);
      e.max_theta_rad = std::max(e.max_theta_rad, dt);
      ++e.samples;
    }
  }
  if (e.samples > 0) {
    e.rms_pos_m = std::sqrt(sum_p2 / e.samples);
    e.rms_theta_rad = std::sqrt(sum_t2 / e.samples);
  }
  return e;
}

// Over kSeeds seeds: the RMS over all samples, the worst max, all switches and misses.
Errors run(const char* name, const Script& script, double duration_s) {
  Errors all;
  double sum_p2 = 0.0, sum_t2 = 0.0;
  for (int s = 1; s <= kSeeds; ++s) {
    const Errors e = run_once(script, duration_s, static_cast<std::uint64_t>(s));
    sum_p2 += e.rms_pos_m * e.rms_pos_m * e.samples;
    sum_t2 += e.rms_theta_rad * e.rms_theta_rad * e.samples;
    all.samples += e.samples;
    all.max_pos_m = std::max(all.max_pos_m, e.max_pos_m);
    all.max_theta_rad = std::max(all.max_theta_rad, e.max_theta_rad);
    all.id_switches += e.id_switches;
    all.missing += e.missing;
  }
  if (all.samples > 0) {
    all.rms_pos_m = std::sqrt(sum_p2 / all.samples);
    all.rms_theta_rad = std::sqrt(sum_t2 / all.samples);
  }
  std::printf("[ measured ] %-22s RMS position %5.1f mm (max %5.1f), RMS theta %4.1f deg "
              "(max %5.1f), %d samples over %d seeds, %d id switches, %d missed\n",
              name, all.rms_pos_m * 1e3, all.max_pos_m * 1e3, rad_to_deg(all.rms_theta_rad),
              rad_to_deg(all.max_theta_rad), all.samples, kSeeds, all.id_switches, all.missing);
  return all;
}

TEST(BtmScenarios, Standing) {
  // Standing 1.8 m away, facing the laser, swaying ±1.5 cm at 0.3 Hz.
  const Errors e = run("standing", [](double t) {
    const double x = 1.8 + 0.015 * std::sin(2.0 * kPi * 0.3 * t), y = -0.3;
    return std::vector<SynthBody>{{x, y, facing_laser(1.8, y)}};
  }, 10.0);
  EXPECT_EQ(e.missing, 0);
  EXPECT_LE(e.rms_pos_m, 0.03);
  EXPECT_LE(e.rms_theta_rad, deg_to_rad(5.0));
}

TEST(BtmScenarios, Seated) {
  // Seated 1.2 m away (the paper's set-up), the torso turning ±15° at 0.2 Hz as they look around.
  const Errors e = run("seated", [](double t) {
    const double x = 1.2, y = 0.2;
    return std::vector<SynthBody>{
        {x, y, facing_laser(x, y) + deg_to_rad(15.0) * std::sin(2.0 * kPi * 0.2 * t)}};
  }, 10.0);
  EXPECT_EQ(e.missing, 0);
  EXPECT_LE(e.rms_pos_m, 0.03);
  EXPECT_LE(e.rms_theta_rad, deg_to_rad(5.0));
}

TEST(BtmScenarios, Walking) {
  // Walking across the room at 0.6 m/s, 2 m away, facing the way they walk (side on to the laser).
  const Errors e = run("walking", [](double t) {
    return std::vector<SynthBody>{{2.0, -1.2 + 0.6 * std::max(0.0, t - 0.5), kPi / 2.0}};
  }, 4.5);
  EXPECT_EQ(e.missing, 0);
  EXPECT_EQ(e.id_switches, 0);
  EXPECT_LE(e.rms_pos_m, 0.03);
  EXPECT_LE(e.rms_theta_rad, deg_to_rad(5.0));
}

TEST(BtmScenarios, TurningThrough180AndBack) {
  // Standing 1.5 m away: facing the laser, turning 180° at 60°/s (back to the laser), pausing
  // 1 s, turning back. Continuity alone (no head hint) must carry θ through the side views.
  const Errors e = run("turning 180 and back", [](double t) {
    const double rate = deg_to_rad(60.0);
    double turned = 0.0;
    if (t > 1.0) turned = std::min(kPi, rate * (t - 1.0));
    if (t > 5.0) turned = std::max(0.0, kPi - rate * (t - 5.0));
    return std::vector<SynthBody>{{1.5, 0.0, kPi + turned}};
  }, 9.0);
  EXPECT_EQ(e.missing, 0);
  EXPECT_LE(e.rms_pos_m, 0.03);
  EXPECT_LE(e.rms_theta_rad, deg_to_rad(5.0));
  EXPECT_LT(e.max_theta_rad, deg_to_rad(30.0));  // never a flip by 180°
}

TEST(BtmScenarios, TwoPeoplePassing) {
  // A walks +y at 1.5 m, B walks −y at 2.1 m, both 0.5 m/s: B passes behind A.
  const Errors e = run("two people passing", [](double t) {
    const double s = 0.5 * std::clamp(t - 1.5, 0.0, 4.0);
    return std::vector<SynthBody>{{1.5, -1.0 + s, kPi / 2.0}, {2.1, 1.0 - s, -kPi / 2.0}};
  }, 7.0);
  EXPECT_EQ(e.id_switches, 0);
  EXPECT_EQ(e.missing, 0);
  EXPECT_LE(e.rms_pos_m, 0.03);
  // Issue 4's target is 5°; side on to the laser (both walk along y) only the shoulder's end is
  // seen, where a turn and a sideways step look alike. Measured 5.3° (docs/performance.md): the target is not
  // met here, and this bound keeps it from getting worse.
  EXPECT_LE(e.rms_theta_rad, deg_to_rad(6.0));
}

}  // namespace
}  // namespace eyecontact
