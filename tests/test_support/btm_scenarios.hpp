#pragma once
// The BTM's accuracy scenarios (docs/tracking.md, "Accuracy"): scripted people scanned by the URG
// emulator itself (test_support/urg_scene_scans.hpp: RoomScene ray cast with the datasheet's
// noise, SCIP 2.0 MD blocks, the driver's codec), tracked, and compared with the script's exact
// truth. tests/unit/tracking/test_btm_scenarios.cpp holds the tracker to bounds on them;
// tests/bench/btm_accuracy.cpp prints the table of scenario × particle count.
//
// Errors count after the first second (birth and convergence) and only while the person is in
// full view (no nearer body covers their bearings). Each person is matched to the nearest track
// within 0.5 m; a change of the matched id is an identity switch.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/sim/room.hpp"
#include "eyecontact/tracking/ellipse_body_tracker.hpp"
#include "test_support/urg_scene_scans.hpp"

namespace eyecontact::test {

struct BtmScenario {
  std::string name;
  double duration_s = 10.0;
  std::function<std::vector<SynthBody>(double t_s)> script;
};

inline double facing_laser(double x, double y) { return std::atan2(-y, -x); }

// The scenarios of the table, in its order.
inline std::vector<BtmScenario> btm_scenarios() {
  std::vector<BtmScenario> all;
  all.push_back({"standing", 10.0, [](double t) {
    // 1.8 m away, facing the laser, swaying ±1.5 cm at 0.3 Hz.
    const double x = 1.8 + 0.015 * std::sin(2.0 * kPi * 0.3 * t), y = -0.3;
    return std::vector<SynthBody>{{x, y, facing_laser(1.8, y)}};
  }});
  all.push_back({"seated, turning +-15 deg", 10.0, [](double t) {
    // 1.2 m away (the paper's set-up), the torso turning ±15° at 0.2 Hz as they look around.
    const double x = 1.2, y = 0.2;
    return std::vector<SynthBody>{
        {x, y, facing_laser(x, y) + deg_to_rad(15.0) * std::sin(2.0 * kPi * 0.2 * t)}};
  }});
  all.push_back({"seated, turned to P1 (CFOV)", 10.0, [](double) {
    // The simulated lab's participant on the seat looking at P1, the painting beside the robot
    // head (the CFOV situation): the body turned as the virtual participant turns it
    // (sim/room.hpp, posture_toward; 22° at the embedded defaults), seen from the laser.
    static const sim::SimRoom room{sim::SimRoomParams{}};
    const Pose2 seat = room.params().seat;
    return std::vector<SynthBody>{{seat.x_m, seat.y_m, room.painting(0).posture.body_yaw_rad}};
  }});
  all.push_back({"walking side-on", 4.5, [](double t) {
    // Across the room at 0.6 m/s, 2 m away, facing the way they walk.
    return std::vector<SynthBody>{{2.0, -1.2 + 0.6 * std::max(0.0, t - 0.5), kPi / 2.0}};
  }});
  all.push_back({"turning 180 deg and back", 9.0, [](double t) {
    // 1.5 m away: facing the laser, turning 180° at 60°/s, pausing 1 s, turning back.
    const double rate = deg_to_rad(60.0);
    double turned = 0.0;
    if (t > 1.0) turned = std::min(kPi, rate * (t - 1.0));
    if (t > 5.0) turned = std::max(0.0, kPi - rate * (t - 5.0));
    return std::vector<SynthBody>{{1.5, 0.0, kPi + turned}};
  }});
  all.push_back({"turning 180 deg, walking off", 9.0, [](double t) {
    // Facing the laser at 1.0 m, turning round at 90°/s, then walking away at 0.4 m/s on a
    // steady heading, slightly oblique (the back to the laser).
    const double heading = deg_to_rad(-15.0);
    const double turned = std::clamp(deg_to_rad(90.0) * (t - 1.0), 0.0, kPi + heading);
    const double walk = 0.4 * std::max(0.0, t - 3.5);
    return std::vector<SynthBody>{{1.0 + walk * std::cos(heading), 0.1 + walk * std::sin(heading),
                                   wrap_angle(kPi + turned)}};
  }});
  all.push_back({"turning 270 deg", 10.0, [](double t) {
    // 1.4 m away, turning on the spot at 45°/s through 270° after a second.
    return std::vector<SynthBody>{
        {1.4, -0.2, wrap_angle(kPi + std::clamp(deg_to_rad(45.0) * (t - 1.0), 0.0, 1.5 * kPi))}};
  }});
  all.push_back({"two people passing", 7.0, [](double t) {
    // A walks +y at 1.5 m, B walks −y at 2.1 m, both 0.5 m/s: B passes behind A.
    const double s = 0.5 * std::clamp(t - 1.5, 0.0, 4.0);
    return std::vector<SynthBody>{{1.5, -1.0 + s, kPi / 2.0}, {2.1, 1.0 - s, -kPi / 2.0}};
  }});
  return all;
}

struct BtmErrors {
  double rms_pos_m = 0.0, rms_theta_rad = 0.0, max_pos_m = 0.0, max_theta_rad = 0.0;
  double mean_theta_rad = 0.0;  // signed: estimate − truth (a bias shows here)
  int samples = 0;
  int id_switches = 0;
  int missing = 0;          // a person in view without a track (after the first second)
  double mean_particles = 0.0;  // particles in use per track and update
  double update_s = 0.0;    // mean wall time of one tracker update
};

// True when body i is in full view: no nearer body covers any of its bearings.
inline bool btm_in_view(const std::vector<SynthBody>& bodies, std::size_t i) {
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

// One seeded run: the emulator's noise seeded by seed + 500, the tracker by seed.
inline BtmErrors run_btm_once(const BtmScenario& sc, BodyTrackerParams p, std::uint64_t seed) {
  constexpr double kScanS = 0.1;
  constexpr int kSettleScans = 10;
  p.seed = seed;
  EllipseBodyTracker tracker(p);
  UrgSceneScans laser(seed + 500);
  SteadyClock clock;
  BtmErrors e;
  double sum_p2 = 0.0, sum_t2 = 0.0, sum_t = 0.0, particles = 0.0, seconds = 0.0;
  int filter_steps = 0, updates = 0;
  std::vector<std::uint32_t> owner;
  const int scans = static_cast<int>(std::lround(sc.duration_s / kScanS));
  const bool dump = std::getenv("BTM_DUMP") != nullptr;
  for (int k = 1; k <= scans; ++k) {
    const std::vector<SynthBody> truth = sc.script(k * kScanS);
    LaserScan scan;
    if (!laser.next(truth, scan)) {
      ++e.missing;
      continue;
    }
    BodySet out;
    const Nanos t0 = clock.now();
    tracker.update(scan, out);
    seconds += to_seconds(clock.now() - t0);
    ++updates;
    for (const TrackStatus& st : tracker.status()) {
      particles += st.step.particles;
      ++filter_steps;
    }
    owner.resize(truth.size(), 0);
    if (dump) {
      std::printf("seed %llu k=%d truth:", static_cast<unsigned long long>(seed), k);
      for (const SynthBody& t : truth) {
        std::printf(" (%.3f %.3f %.1f)", t.x_m, t.y_m, rad_to_deg(t.theta_rad));
      }
      std::printf(" | out:");
      for (std::size_t j = 0; j < out.count; ++j) {
        const BodyEstimate& b = out.bodies[j];
        std::printf(" #%u (%.3f %.3f %.1f)", b.id, b.pose.x_m, b.pose.y_m,
                    rad_to_deg(b.pose.yaw_rad));
      }
      for (const TrackStatus& st : tracker.status()) {
        std::printf(" [#%u n=%d ess=%.0f d=%.3f v=%d m=%d%s]", st.id, st.step.particles,
                    st.step.ess, st.step.d_max_m, st.step.visible_points, st.misses,
                    st.step.flipped_by_motion ? " flip" : "");
      }
      std::printf("\n");
    }
    if (k <= kSettleScans) continue;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (!btm_in_view(truth, i)) continue;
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
      const double signed_dt = angle_diff(best->pose.yaw_rad, truth[i].theta_rad);
      const double dt = std::abs(signed_dt);
      sum_p2 += best_d * best_d;
      sum_t2 += dt * dt;
      sum_t += signed_dt;
      e.max_pos_m = std::max(e.max_pos_m, best_d);
      e.max_theta_rad = std::max(e.max_theta_rad, dt);
      ++e.samples;
    }
  }
  if (e.samples > 0) {
    e.rms_pos_m = std::sqrt(sum_p2 / e.samples);
    e.rms_theta_rad = std::sqrt(sum_t2 / e.samples);
    e.mean_theta_rad = sum_t / e.samples;
  }
  e.mean_particles = filter_steps > 0 ? particles / filter_steps : 0.0;
  e.update_s = updates > 0 ? seconds / updates : 0.0;
  return e;
}

// Seeds 1..seeds: the RMS over all samples, the worst max, all switches and misses.
inline BtmErrors run_btm(const BtmScenario& sc, const BodyTrackerParams& p, int seeds) {
  BtmErrors all;
  double sum_p2 = 0.0, sum_t2 = 0.0;
  for (int s = 1; s <= seeds; ++s) {
    const BtmErrors e = run_btm_once(sc, p, static_cast<std::uint64_t>(s));
    sum_p2 += e.rms_pos_m * e.rms_pos_m * e.samples;
    sum_t2 += e.rms_theta_rad * e.rms_theta_rad * e.samples;
    all.mean_theta_rad += e.mean_theta_rad * e.samples;
    all.samples += e.samples;
    all.max_pos_m = std::max(all.max_pos_m, e.max_pos_m);
    all.max_theta_rad = std::max(all.max_theta_rad, e.max_theta_rad);
    all.id_switches += e.id_switches;
    all.missing += e.missing;
    all.mean_particles += e.mean_particles / seeds;
    all.update_s += e.update_s / seeds;
  }
  if (all.samples > 0) {
    all.rms_pos_m = std::sqrt(sum_p2 / all.samples);
    all.rms_theta_rad = std::sqrt(sum_t2 / all.samples);
    all.mean_theta_rad /= all.samples;
  }
  return all;
}

}  // namespace eyecontact::test
