// EllipseBodyTracker end to end on synthetic URG-04LX scans (BTM, paper §4.2 and Table 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include "eyecontact/tracking/ellipse_body_tracker.hpp"
#include "test_support/scan_synth.hpp"

namespace eyecontact {
namespace {

using test::SynthBody;

struct Frame {
  std::vector<SynthBody> truth;
  BodySet out;
  std::vector<TrackStatus> status;
};

using Scene = std::function<std::vector<SynthBody>(int k)>;
using Before = std::function<void(int k, const std::vector<SynthBody>& truth,
                                  EllipseBodyTracker& tracker)>;

std::vector<Frame> run(const Scene& scene, int scans, std::uint64_t seed,
                       const BodyTrackerParams& params = {}, const Before& before = {},
                       const std::function<void(LaserScan&, std::mt19937_64&)>& corrupt = {}) {
  BodyTrackerParams p = params;
  p.seed = seed;
  EllipseBodyTracker tracker(p);
  test::ScanSynth synth(p.laser_pose, test::SynthRoom{}, seed + 1000);
  std::mt19937_64 corrupt_rng(seed + 2000);
  std::vector<Frame> frames;
  for (int k = 0; k < scans; ++k) {
    Frame f;
    f.truth = scene(k);
    LaserScan scan = synth.scan(f.truth, static_cast<std::uint32_t>(k));
    if (corrupt) corrupt(scan, corrupt_rng);
    if (before) before(k, f.truth, tracker);
    tracker.update(scan, f.out);
    f.status = tracker.status();
    if (std::getenv("BTM_DUMP") != nullptr) {
      std::printf("k=%d truth:", k);
      for (const SynthBody& t : f.truth) {
        std::printf(" (%.3f %.3f %.1f)", t.x_m, t.y_m, rad_to_deg(t.theta_rad));
      }
      std::printf(" | out:");
      for (std::size_t i = 0; i < f.out.count; ++i) {
        const BodyEstimate& b = f.out.bodies[i];
        std::printf(" #%u (%.3f %.3f %.1f c=%.2f)", b.id, b.pose.x_m, b.pose.y_m,
                    rad_to_deg(b.pose.yaw_rad), b.confidence);
      }
      for (const TrackStatus& st : f.status) {
        std::printf(" [#%u ess=%.0f a=%.2f d=%.3f v=%d m=%d]", st.id, st.step.ess, st.step.alpha,
                    st.step.d_max_m, st.step.visible_points, st.misses);
      }
      std::printf("\n");
    }
    frames.push_back(f);
  }
  return frames;
}

double facing_laser(double x, double y) { return std::atan2(-y, -x); }

TEST(BodyTracker, StaticPersonIsFoundWithinAFewCentimetres) {
  const double x = 1.6, y = 0.4;
  const auto frames = run([&](int) { return std::vector<SynthBody>{{x, y, facing_laser(x, y)}}; },
                          40, 7);
  // Born after birth_scans consistent scans, reported once its contour fitted (a scan or two).
  int first = -1;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].out.count > 0 && first < 0) first = static_cast<int>(k);
  }
  ASSERT_GE(first, 2);
  EXPECT_LE(first, 5);
  double worst = 0.0, worst_theta = 0.0;
  for (std::size_t k = 20; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].out.count, 1);
    const BodyEstimate& b = frames[k].out.bodies[0];
    EXPECT_EQ(b.id, 1u);
    worst = std::max(worst, std::hypot(b.pose.x_m - x, b.pose.y_m - y));
    worst_theta = std::max(worst_theta, std::abs(angle_diff(b.pose.yaw_rad, facing_laser(x, y))));
    EXPECT_NEAR(b.distance_m, std::hypot(b.pose.x_m, b.pose.y_m), 1e-9);
    EXPECT_GT(b.confidence, 0.05);
  }
  std::printf("[ measured ] static: max position error %.1f mm, max theta error %.1f deg\n",
              worst * 1000.0, rad_to_deg(worst_theta));
  EXPECT_LT(worst, 0.04);
  EXPECT_LT(worst_theta, deg_to_rad(10.0));
}

TEST(BodyTracker, EmptyRoomWithWallsGivesNoTrack) {
  const auto frames = run([](int) { return std::vector<SynthBody>{}; }, 50, 3);
  for (const Frame& f : frames) EXPECT_EQ(f.out.count, 0);
}

TEST(BodyTracker, PersonWalkingAlongALineIsTracked) {
  // 0.5 m/s across the laser's view at 2 m, facing where they walk (side-on to the laser).
  auto scene = [](int k) {
    const double y = -1.0 + 0.05 * std::max(0, k - 10);
    return std::vector<SynthBody>{{2.0, std::min(y, 1.0), kPi / 2}};
  };
  const auto frames = run(scene, 60, 11);
  double sum2 = 0.0, worst = 0.0;
  int n = 0;
  for (std::size_t k = 5; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].out.count, 1) << "scan " << k;
    const BodyEstimate& b = frames[k].out.bodies[0];
    EXPECT_EQ(b.id, 1u);
    const double e = std::hypot(b.pose.x_m - frames[k].truth[0].x_m,
                                b.pose.y_m - frames[k].truth[0].y_m);
    sum2 += e * e;
    worst = std::max(worst, e);
    ++n;
  }
  const double rms = std::sqrt(sum2 / n);
  std::printf("[ measured ] walking 0.5 m/s: RMS position error %.1f mm, max %.1f mm\n",
              rms * 1000.0, worst * 1000.0);
  EXPECT_LT(rms, 0.05);
  EXPECT_LT(worst, 0.12);
}

TEST(BodyTracker, APersonBornTurnedAwayIsNotFoldedOntoTheFarSide) {
  // Seated 1.2 m away, turned 55° from facing the laser (the simulated lab's participant looking
  // at a painting out of view: no head hint). The birth's half circle holds the truth; the cloud
  // must gather there, not on the same ellipse turned by π.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const double theta = wrap_angle(kPi + deg_to_rad(55.0) * (seed % 2 == 0 ? 1.0 : -1.0));
    const auto frames = run([&](int) { return std::vector<SynthBody>{{1.2, 0.0, theta}}; }, 40,
                            seed);
    for (std::size_t k = 20; k < frames.size(); ++k) {
      ASSERT_EQ(frames[k].out.count, 1) << "seed " << seed << " scan " << k;
      EXPECT_LT(std::abs(angle_diff(frames[k].out.bodies[0].pose.yaw_rad, theta)),
                deg_to_rad(15.0))
          << "seed " << seed << " scan " << k;
    }
  }
}

TEST(BodyTracker, WalkingOnWithTheBackAheadFlipsTheCloud) {
  // Born facing away (walking away from the laser, so the birth's half circle is wrong): the
  // motion says where the front is within a couple of seconds of walking.
  auto scene = [](int k) {
    const double x = 1.0 + 0.05 * std::max(0, k - 10);  // 0.5 m/s away from the laser
    return std::vector<SynthBody>{{x, 0.2, 0.0}};
  };
  const auto frames = run(scene, 40, 3);
  int flips = 0;
  for (const Frame& f : frames) {
    for (const TrackStatus& st : f.status) flips += st.step.flipped_by_motion ? 1 : 0;
  }
  EXPECT_GE(flips, 1);
  for (std::size_t k = 30; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].out.count, 1);
    EXPECT_LT(std::abs(angle_diff(frames[k].out.bodies[0].pose.yaw_rad, 0.0)), deg_to_rad(20.0))
        << "scan " << k;
  }
}

TEST(BodyTracker, AnUncertainTrackGetsMoreParticlesThanAStillOne) {
  // KLD-sampling counts the bins of the predicted particles: a person in plain view keeps a
  // tight cloud and a moderate count; one the laser lost for half a second (a dropout of the
  // body's returns) comes back from a spread cloud and gets more, up to body.particles.
  BodyTrackerParams p;
  auto corrupt_from = [](int k) { return k >= 40 && k < 45; };
  int k_now = 0;
  auto before = [&](int k, const std::vector<SynthBody>&, EllipseBodyTracker&) { k_now = k; };
  auto corrupt = [&](LaserScan& s, std::mt19937_64&) {
    if (!corrupt_from(k_now + 1)) return;  // `corrupt` runs before `before` for the same scan
    for (std::size_t i = 0; i < s.count; ++i) {
      if (s.ranges_mm[i] < 2500) s.ranges_mm[i] = 1;  // error code: the body's returns are gone
    }
  };
  const auto frames = run([](int) { return std::vector<SynthBody>{{1.5, 0.0, kPi}}; }, 60, 5, p,
                          before, corrupt);
  double still = 0.0;
  int after = 0, max_seen = 0;
  for (std::size_t k = 20; k < 40; ++k) still += frames[k].status.at(0).step.particles / 20.0;
  for (std::size_t k = 45; k < 52; ++k) {
    after = std::max(after, frames[k].status.at(0).step.particles);
  }
  for (const Frame& f : frames) {
    for (const TrackStatus& st : f.status) {
      EXPECT_GE(st.step.particles, p.min_particles);
      EXPECT_LE(st.step.particles, p.particles);
      max_seen = std::max(max_seen, st.step.particles);
    }
  }
  std::printf("[ measured ] particles in use: %.0f in plain view, up to %d after a 0.5 s dropout "
              "(bounds %d..%d)\n",
              still, after, p.min_particles, p.particles);
  EXPECT_EQ(max_seen, p.particles);  // the birth takes them all
  EXPECT_LT(still, 0.8 * p.particles);
  EXPECT_GT(after, 1.3 * still);
  ASSERT_EQ(frames.back().out.count, 1);
  EXPECT_NEAR(frames.back().out.bodies[0].pose.x_m, 1.5, 0.03);
}

struct TurnResult {
  double rms_deg = 0.0, max_deg = 0.0, max_unhinted_deg = 0.0;
  int hinted = 0, scans = 0;
  bool always_one_track = true;
};

// A person at 1.5 m turns in place (CCW, 10°/s) from facing the laser to facing away and on to
// 270°. The camera sits by the laser; HDTM gives the head yaw (here: body yaw + 3° noise, the
// paper's head-tracking error) only while the face is within ±90° of the camera.
TurnResult slow_turn(std::uint64_t seed) {
  const double x = 1.5, y = 0.0;
  const double start = facing_laser(x, y);
  const int hold = 20, turn = 270;  // scans: 2 s still, 27 s turning (1°/scan), 2 s still
  auto theta_at = [&](int k) {
    const int t = std::clamp(k - hold, 0, turn);
    return wrap_angle(start + deg_to_rad(static_cast<double>(t)));
  };
  auto scene = [&](int k) { return std::vector<SynthBody>{{x, y, theta_at(k)}}; };
  std::mt19937_64 hint_rng(seed + 5);
  std::normal_distribution<double> hint_noise(0.0, deg_to_rad(3.0));
  TurnResult r;
  auto before = [&](int, const std::vector<SynthBody>& truth, EllipseBodyTracker& tr) {
    const double to_camera = std::atan2(-truth[0].y_m, -truth[0].x_m);
    if (std::abs(angle_diff(truth[0].theta_rad, to_camera)) < deg_to_rad(90.0)) {
      tr.set_heading_hint(truth[0].theta_rad + hint_noise(hint_rng), 0.9);
      ++r.hinted;
    }
  };
  const auto frames = run(scene, hold + turn + 20, seed, {}, before);
  double sum2 = 0.0;
  for (std::size_t k = 10; k < frames.size(); ++k) {
    if (frames[k].out.count != 1 || frames[k].out.bodies[0].id != 1u) {
      r.always_one_track = false;
      continue;
    }
    const double e = rad_to_deg(std::abs(angle_diff(frames[k].out.bodies[0].pose.yaw_rad,
                                                    frames[k].truth[0].theta_rad)));
    sum2 += e * e;
    r.max_deg = std::max(r.max_deg, e);
    if (static_cast<int>(k) > hold + 90) r.max_unhinted_deg = std::max(r.max_unhinted_deg, e);
    ++r.scans;
  }
  r.rms_deg = std::sqrt(sum2 / std::max(1, r.scans));
  return r;
}

TEST(BodyTracker, OrientationOverASlow270DegreeTurn) {
  const TurnResult r = slow_turn(21);
  std::printf("[ measured ] 270 deg turn (seed 21): theta RMS %.2f deg, max %.2f deg (max %.2f deg "
              "once the face is out of view), %d hinted scans of %d\n",
              r.rms_deg, r.max_deg, r.max_unhinted_deg, r.hinted, r.scans);
  EXPECT_TRUE(r.always_one_track);
  EXPECT_LT(r.rms_deg, 8.0);
  EXPECT_LT(r.max_deg, 25.0);  // never a 180° flip
}

TEST(BodyTracker, OrientationOverTheTurnAcrossSeeds) {
  // The paper claims < 6° over 270°; these are the figures this filter actually reaches.
  double worst_rms = 0.0, worst_max = 0.0, sum_rms = 0.0;
  const int seeds = 5;
  for (int s = 1; s <= seeds; ++s) {
    const TurnResult r = slow_turn(static_cast<std::uint64_t>(100 + s));
    EXPECT_TRUE(r.always_one_track) << "seed " << s;
    worst_rms = std::max(worst_rms, r.rms_deg);
    worst_max = std::max(worst_max, r.max_deg);
    sum_rms += r.rms_deg;
  }
  std::printf("[ measured ] 270 deg turn over %d seeds: mean RMS %.2f deg, worst RMS %.2f deg, "
              "worst max %.2f deg\n",
              seeds, sum_rms / seeds, worst_rms, worst_max);
  EXPECT_LT(worst_rms, 9.0);
  EXPECT_LT(worst_max, 30.0);
}

TEST(BodyTracker, TwoPeoplePassingKeepStableIds) {
  // A walks +y at 1.5 m, B walks −y at 2.1 m: they pass 0.6 m apart, B hidden behind A.
  auto scene = [](int k) {
    const double s = 0.05 * std::clamp(k - 15, 0, 40);  // 0.5 m/s after 1.5 s standing
    return std::vector<SynthBody>{{1.5, -1.0 + s, kPi / 2}, {2.1, 1.0 - s, -kPi / 2}};
  };
  const auto frames = run(scene, 70, 31);
  std::map<std::uint32_t, int> owner;  // id → index of the person it follows
  double worst = 0.0;
  for (std::size_t k = 10; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].out.count, 2) << "scan " << k;
    for (std::size_t i = 0; i < 2; ++i) {
      const BodyEstimate& b = frames[k].out.bodies[i];
      int nearest = 0;
      double d[2];
      for (int j = 0; j < 2; ++j) {
        d[j] = std::hypot(b.pose.x_m - frames[k].truth[static_cast<std::size_t>(j)].x_m,
                          b.pose.y_m - frames[k].truth[static_cast<std::size_t>(j)].y_m);
      }
      nearest = d[1] < d[0] ? 1 : 0;
      auto [it, inserted] = owner.emplace(b.id, nearest);
      EXPECT_EQ(it->second, nearest) << "id " << b.id << " swapped at scan " << k;
      worst = std::max(worst, d[nearest]);
    }
  }
  EXPECT_EQ(owner.size(), 2u);
  std::printf("[ measured ] two people passing 0.6 m apart: max position error %.1f mm\n",
              worst * 1000.0);
  EXPECT_LT(worst, 0.25);
  // The target is the nearer person (A) unless asked otherwise.
  EXPECT_EQ(owner[frames.back().out.bodies[0].id], 0);
}

TEST(BodyTracker, SetTargetChoosesTheId) {
  auto scene = [](int) {
    return std::vector<SynthBody>{{1.2, -0.6, facing_laser(1.2, -0.6)},
                                  {2.2, 0.6, facing_laser(2.2, 0.6)}};
  };
  BodyTrackerParams p;
  std::uint32_t far_id = 0;
  auto before = [&](int k, const std::vector<SynthBody>&, EllipseBodyTracker& tr) {
    if (k == 15) {
      for (const TrackStatus& s : tr.status()) {
        if (s.id != tr.target_id()) far_id = s.id;
      }
      tr.set_target(far_id);
    }
  };
  const auto frames = run(scene, 20, 41, p, before);
  ASSERT_NE(far_id, 0u);
  EXPECT_NEAR(frames[14].out.bodies[0].pose.x_m, 1.2, 0.1);  // nearest by default
  EXPECT_EQ(frames.back().out.bodies[0].id, far_id);
  EXPECT_NEAR(frames.back().out.bodies[0].pose.x_m, 2.2, 0.1);
}

TEST(BodyTracker, ErrorCodesAreIgnored) {
  const double x = 1.4, y = -0.3;
  auto corrupt = [](LaserScan& s, std::mt19937_64& rng) {
    std::uniform_int_distribution<int> code(0, 19);
    std::bernoulli_distribution hit(0.25);
    for (std::size_t i = 0; i < s.count; ++i) {
      if (hit(rng)) s.ranges_mm[i] = static_cast<std::uint16_t>(code(rng));
    }
  };
  const auto frames = run([&](int) { return std::vector<SynthBody>{{x, y, facing_laser(x, y)}}; },
                          40, 9, {}, {}, corrupt);
  for (std::size_t k = 10; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].out.count, 1);
    const BodyEstimate& b = frames[k].out.bodies[0];
    EXPECT_LT(std::hypot(b.pose.x_m - x, b.pose.y_m - y), 0.05);
    EXPECT_GT(b.distance_m, 0.5);  // no phantom at the 0..19 mm "ranges"
  }
}

TEST(BodyTracker, SameSeedSameOutputDifferentSeedDifferent) {
  auto scene = [](int k) {
    return std::vector<SynthBody>{{1.5, -0.5 + 0.02 * k, kPi / 2}, {2.4, 0.5, kPi}};
  };
  // Same scans for all three runs (the synthesiser is seeded separately below).
  auto go = [&](std::uint64_t tracker_seed) {
    BodyTrackerParams p;
    p.seed = tracker_seed;
    EllipseBodyTracker tracker(p);
    test::ScanSynth synth(p.laser_pose, test::SynthRoom{}, 77);
    std::vector<BodySet> out;
    for (int k = 0; k < 30; ++k) {
      BodySet s;
      tracker.update(synth.scan(scene(k), static_cast<std::uint32_t>(k)), s);
      out.push_back(s);
    }
    return out;
  };
  const auto a = go(5), b = go(5), c = go(6);
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].count, b[k].count);
    for (std::size_t i = 0; i < a[k].count; ++i) {
      EXPECT_EQ(a[k].bodies[i].id, b[k].bodies[i].id);
      EXPECT_EQ(a[k].bodies[i].pose.x_m, b[k].bodies[i].pose.x_m);  // bitwise
      EXPECT_EQ(a[k].bodies[i].pose.y_m, b[k].bodies[i].pose.y_m);
      EXPECT_EQ(a[k].bodies[i].pose.yaw_rad, b[k].bodies[i].pose.yaw_rad);
      EXPECT_EQ(a[k].bodies[i].confidence, b[k].bodies[i].confidence);
    }
    if (a[k].count > 0 && c[k].count > 0 && a[k].bodies[0].pose.x_m != c[k].bodies[0].pose.x_m) {
      differs = true;
    }
  }
  EXPECT_TRUE(differs);
}

TEST(BodyTracker, EffectiveSampleSizeIsReportedPerStep) {
  const double x = 1.5, y = 0.2;
  const auto frames = run([&](int) { return std::vector<SynthBody>{{x, y, facing_laser(x, y)}}; },
                          30, 13);
  BodyTrackerParams p;
  int resampled = 0;
  double ess_sum = 0.0;
  int n = 0;
  for (std::size_t k = 5; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].status.size(), 1u);
    const BodyFilterStep& s = frames[k].status[0].step;
    EXPECT_GE(s.ess, 1.0);
    EXPECT_LE(s.ess, p.particles + 1e-6);
    EXPECT_GT(s.visible_points, 5);
    resampled += s.resampled ? 1 : 0;
    ess_sum += s.ess;
    ++n;
  }
  std::printf("[ measured ] mean ESS %.1f of %d particles, resampled in %d of %d steps\n",
              ess_sum / n, p.particles, resampled, n);
  EXPECT_GT(resampled, 0);
}

TEST(BodyTracker, PersonLeavingIsDroppedAfterMisses) {
  auto scene = [](int k) {
    if (k < 20) return std::vector<SynthBody>{{1.5, 0.0, kPi}};
    return std::vector<SynthBody>{};
  };
  const auto frames = run(scene, 45, 17);
  EXPECT_EQ(frames[19].out.count, 1);
  BodyTrackerParams p;
  EXPECT_EQ(frames[20 + p.death_misses + 2].out.count, 0);
}

}  // namespace
}  // namespace eyecontact
