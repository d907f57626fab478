// The beam model (beam_model.hpp): the ray cast against the ellipse, the window of rays, the
// terms of one particle's cost; KLD-sampling's count.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "eyecontact/tracking/beam_model.hpp"
#include "eyecontact/tracking/body_filter.hpp"
#include "eyecontact/tracking/scan_points.hpp"
#include "test_support/scan_synth.hpp"

namespace eyecontact {
namespace {

// Range along (ux, uy) from (lx, ly) to the ellipse (centre, θ, semi-axes a across, b along θ) by
// marching and bisection on the implicit function: an independent check of the closed form.
double marched_range(double lx, double ly, double ux, double uy, double x, double y, double theta,
                     double a, double b) {
  auto inside = [&](double t) {
    const double px = lx + t * ux - x, py = ly + t * uy - y;
    const double f = std::cos(theta) * px + std::sin(theta) * py;   // along b
    const double g = -std::sin(theta) * px + std::cos(theta) * py;  // along a
    return (f / b) * (f / b) + (g / a) * (g / a) <= 1.0;
  };
  const double step = 1e-4;
  for (double t = 0.0; t < 6.0; t += step) {
    if (inside(t)) {
      double lo = t - step, hi = t;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (inside(mid) ? hi : lo) = mid;
      }
      return hi;
    }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(BeamModel, TheRayCastAgreesWithMarchingAlongTheRay) {
  BodyTrackerParams p;
  const BeamModel model(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-0.6, 0.6), ang(-kPi, kPi), off(-0.4, 0.4);
  int hits = 0, misses = 0;
  for (int k = 0; k < 400; ++k) {
    const double x = 1.5 + pos(rng), y = pos(rng), theta = ang(rng);
    const double lx = 0.1 * pos(rng), ly = 0.1 * pos(rng);
    const double bearing = std::atan2(y - ly, x - lx) + off(rng);
    const double ux = std::cos(bearing), uy = std::sin(bearing);
    const EllipseRays e = model.prepare(x, y, std::cos(theta), std::sin(theta), lx, ly);
    const double ours = BeamModel::expected_range(e, ux, uy);
    const double marched = marched_range(lx, ly, ux, uy, x, y, theta, p.shoulder_semi_axis_m,
                                         p.depth_semi_axis_m);
    if (std::isinf(marched)) {
      ++misses;
      // A ray that grazes within float precision may count as a hit: then it is at the edge.
      if (!std::isinf(ours)) {
        EXPECT_LT(std::abs(ours - std::hypot(x - lx, y - ly)), 0.3) << k;
      }
      continue;
    }
    ++hits;
    ASSERT_FALSE(std::isinf(ours)) << "k=" << k;
    EXPECT_NEAR(ours, marched, 2e-4) << "k=" << k;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 50);
}

struct RayScene {
  BodyTrackerParams p;
  LaserGeometry laser = LaserGeometry::from(p);
  ScanPoints points;
  BeamWindow window;
  BeamModel model{p};

  RayScene(const test::SynthBody& body, bool noise, std::uint64_t seed = 1) {
    test::ScanSynth synth(p.laser_pose, test::SynthRoom{}, seed, noise);
    const std::array<test::SynthBody, 1> bodies{body};
    scan_to_points(synth.scan(bodies, 0), laser, p.tracking_distance_m, points);
    build_beam_window(laser, points, {body.x_m, body.y_m}, nullptr, 0, p, window);
  }
  float cost(double x, double y, double theta) const {
    return model.cost(window, model.prepare(x, y, std::cos(theta), std::sin(theta), 0.0, 0.0));
  }
};

TEST(BeamModel, TheWindowCoversTheBodyInWholeBlocks) {
  const RayScene s({1.5, 0.2, kPi}, false);
  EXPECT_EQ(s.window.count % BeamWindow::kLanes, 0);
  EXPECT_EQ(s.window.body_count % BeamWindow::kLanes, 0);
  EXPECT_LE(s.window.count, s.p.beam_max_rays + 2 * BeamWindow::kLanes);
  // The body rays first, then the others.
  for (int j = 0; j < s.window.count; ++j) {
    const bool body = s.window.body[static_cast<std::size_t>(j)] != 0.0F;
    if (body) {
      EXPECT_LT(j, s.window.body_count) << j;
    }
  }
  // The window spans the body ± margin: (0.23 + 0.10) m at 1.5 m is ±12.7°, 73 steps of 0.35°;
  // at most beam_max_rays of them, every stride-th.
  const int span = s.window.last_step - s.window.first_step + 1;
  EXPECT_NEAR(span, 73, 2);
  EXPECT_EQ(s.window.stride, (span + s.p.beam_max_rays - 1) / s.p.beam_max_rays);
  // 0.46 m of shoulders at 1.5 m: ≈ 17.5° ≈ 50 steps, every stride-th one a body ray.
  EXPECT_GT(s.window.body_rays, 44 / s.window.stride);
  EXPECT_LT(s.window.body_rays, 56 / s.window.stride + 1);
  int past = 0;
  for (int j = 0; j < s.window.count; ++j) {
    if (s.window.body[static_cast<std::size_t>(j)] == 0.0F &&
        s.window.range_m[static_cast<std::size_t>(j)] >= ScanPoints::kNothingM) {
      ++past;  // rays past the body that saw nothing in range: the negative information
    }
  }
  EXPECT_GT(past, 4);
  // Every ray at most beam_max_rays: with all 64 a near body gets every step.
  BodyTrackerParams wide = s.p;
  wide.beam_max_rays = BeamWindow::kMaxRays;
  BeamWindow w;
  build_beam_window(s.laser, s.points, {1.5, 0.2}, nullptr, 0, wide, w);
  EXPECT_EQ(w.stride, 2);
  EXPECT_GT(w.body_rays, s.window.body_rays);
}

TEST(BeamModel, TheTruePoseCostsLeastAndEachTermPunishesItsError) {
  const test::SynthBody body{1.5, 0.0, kPi};
  const RayScene s(body, false);
  const float truth = s.cost(body.x_m, body.y_m, body.theta_rad);
  EXPECT_LT(truth, 1e-4F);  // noiseless: every return on the ellipse to quantisation
  // Nearer by 3 cm: every body ray's return 3 cm behind the ellipse's outline, or less where the
  // outline slopes away; the nearer ellipse also spans more rays, which look through its edges.
  const float nearer = s.cost(1.47, 0.0, kPi);
  EXPECT_GT(nearer, static_cast<float>(s.window.body_rays) * 0.5F * 0.03F * 0.03F);
  EXPECT_LT(nearer, 2.0F * static_cast<float>(s.window.body_rays) * 0.03F * 0.03F);
  // 5 cm sideways: the returns of one shoulder lie outside, rays past the other look through.
  EXPECT_GT(s.cost(1.5, 0.05, kPi), 20.0F * truth + 0.005F);
  // Turned by 20°.
  EXPECT_GT(s.cost(1.5, 0.0, kPi + deg_to_rad(20.0)), 20.0F * truth + 0.002F);
  // Front and back are the same ellipse.
  EXPECT_NEAR(s.cost(1.5, 0.0, 0.0), truth, 1e-4F);
  // Far behind the body (hidden by it): the returns lie 40 cm in front of it: clipped, worse.
  EXPECT_GT(s.cost(1.9, 0.0, kPi), 0.5 * s.window.body_rays * s.p.beam_clip_m * s.p.beam_clip_m);
  // Just behind it, 10 cm: the outline's distance, a little less than 10 cm on each body ray.
  EXPECT_GT(s.cost(1.6, 0.0, kPi), s.cost(1.55, 0.0, kPi));
  EXPECT_GT(s.cost(1.55, 0.0, kPi), nearer);
}

// The best θ over a grid, by the beam model's cost and by the paper's α.
struct BestTheta {
  double beam_rad, alpha_rad;
};
BestTheta best_theta(const test::SynthBody& body, bool noise, std::uint64_t seed) {
  const RayScene s(body, noise, seed);
  EllipseLikelihood alpha(s.p);
  double best_cost = std::numeric_limits<double>::infinity(), best_la = -best_cost;
  BestTheta best{0.0, 0.0};
  for (double d = -15.0; d <= 15.0; d += 0.25) {
    const double theta = body.theta_rad + deg_to_rad(d);
    const double c = s.cost(body.x_m, body.y_m, theta);
    if (c < best_cost) {
      best_cost = c;
      best.beam_rad = theta;
    }
    int visible = 0;
    double d_max = 0.0;
    const double la = alpha.log_alpha(body.x_m, body.y_m, theta, s.laser, s.points,
                                      s.points.first_step, s.points.last_step, nullptr, 0,
                                      visible, d_max);
    if (la > best_la) {
      best_la = la;
      best.alpha_rad = theta;
    }
  }
  return best;
}

TEST(BeamModel, ATurnedBodyIsNotReadAsMoreTurned) {
  // The simulated lab's participant looking at the painting beside the robot head: seated
  // 1.2 m from the laser, the body turned 22° from facing it. The paper's α, which only asks
  // whether the visible contour lies on the scan, prefers a θ turned further; the beam model
  // finds the true one, noiseless and over noisy scans.
  for (const double turn_deg : {0.0, 10.0, 22.0, -22.0, 35.0}) {
    const test::SynthBody body{1.2, 0.0, kPi + deg_to_rad(turn_deg)};
    const BestTheta clean = best_theta(body, false, 1);
    EXPECT_LT(std::abs(rad_to_deg(angle_diff(clean.beam_rad, body.theta_rad))), 1.01)
        << turn_deg;
    double sum2 = 0.0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const BestTheta noisy = best_theta(body, true, seed);
      sum2 += std::pow(rad_to_deg(angle_diff(noisy.beam_rad, body.theta_rad)), 2);
    }
    std::printf("[ measured ] body turned %+5.1f deg: best theta by the beam model %+5.2f deg "
                "(noisy scans: RMS %.2f deg), by the paper's alpha %+5.2f deg\n",
                turn_deg, rad_to_deg(angle_diff(clean.beam_rad, body.theta_rad)),
                std::sqrt(sum2 / 10.0), rad_to_deg(angle_diff(clean.alpha_rad, body.theta_rad)));
    EXPECT_LT(std::sqrt(sum2 / 10.0), 2.0) << turn_deg;
  }
}

TEST(Kld, TheRequiredCountGrowsWithTheBinsAndStaysInItsBounds) {
  BodyTrackerParams p;
  p.particles = 1000;
  p.min_particles = 100;
  p.kld_epsilon = 0.05;
  const BodyParticleFilter f(p);
  EXPECT_EQ(f.kld_required(1), 100);
  int last = 0;
  for (int k = 2; k < 400; ++k) {
    const int n = f.kld_required(k);
    EXPECT_GE(n, last) << k;
    EXPECT_LE(n, 1000);
    last = n;
  }
  EXPECT_EQ(f.kld_required(400), 1000);
  // Fox (2003)'s bound at ε = 0.05, z = 2.326: k = 10 bins → 9/0.1 · (1 − 2/81 + √(2/81)·z)³
  // = 216.9, so 217 particles.
  EXPECT_EQ(f.kld_required(10), 217);
}

}  // namespace
}  // namespace eyecontact
