#pragma once
// The beam model of one tracked body: what each laser ray should see of an ellipse at a
// particle's pose, against what it saw. Not in the paper, whose likelihood α = exp(−d_max²/σ_d)
// only asks whether the visible contour lies near some scan point (body_filter.hpp keeps it for
// the track's confidence). That one-sided test scores a turned ellipse well as long as the part of
// its outline it calls visible lies on the scan, and the part it calls visible shrinks as the
// ellipse turns edge-on: a seated person turned 20° away read 6–8° too far turned. The beam model
// scores every ray near the body both ways (docs/tracking.md):
//   - a ray whose return lies on this body (a "body ray"): the distance of the return from the
//     particle's ellipse (its first-order, Sampson, distance: (|Q|² − 1)/|∇|, Q the return in the
//     frame where the ellipse is the unit circle). Whether the ray hits or misses the ellipse,
//     the scan has body where the particle has none, or the other way round. A perpendicular
//     distance counts a ray at grazing incidence, whose range error is large for any small
//     change of pose, by what it says about the outline only: the range error along such rays
//     made the estimate of a turned body biased under noise;
//   - a ray that returned from farther away, or from nothing, but hits the ellipse on the way (cast
//     against it): the length of its chord through the ellipse ("negative information": the
//     laser looked through where the particle puts the body);
//   - a ray stopped nearer than the ellipse by someone or something else: nothing (occluded).
// Each term is a squared distance in m², clipped at clip_m² so that an arm or a bag costs no more
// than a miss. The window of rays is a table made once per scan and track: up to kMaxBeams rays
// across the body's predicted bearing ± its half-width, every stride-th step. The per-particle
// cost is a loop over those rays in blocks of kLanes without branches or transcendental calls
// (a division, and for the other rays a square root, per ray; SIMD packets), no allocation.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "eyecontact/tracking/body_tracker_params.hpp"
#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact {

struct BeamWindow {
  static constexpr int kLanes = 4;       // one SIMD packet of floats
  static constexpr int kMaxRays = 64;    // beam_max_rays is clamped to this
  static constexpr int kMaxBeams = kMaxRays + 2 * kLanes;  // the rays and both groups' padding
  // Rays [0, body_count) are body rays (then padding), [body_count, count) the others (then
  // padding); each group padded to whole blocks of kLanes with rays that cost nothing.
  int count = 0;
  int body_count = 0;
  int body_rays = 0;    // the body rays without the padding
  int first_step = 0, last_step = -1, stride = 1;  // the steps covered: first..last, every stride
  // Per ray: unit direction (room frame), its products (for A = uᵀMu), the measured range (m; −1
  // when the ray gave no return, which says nothing), the return relative to the laser
  // (range·u), and 1 for a body ray, else 0.
  alignas(32) std::array<float, kMaxBeams> ux{}, uy{}, uxx{}, uyy{}, uxy2{}, range_m{}, qx{}, qy{},
      body{};
};

// Fills `w` for the body predicted at `centre_m`: the rays across its bearing ± the body's
// half-width plus margin_m, and which of their returns are this body's (within
// shoulder_semi_axis_m + explained_margin_m of the centre, and nearer to it than to any of the
// `others`).
void build_beam_window(const LaserGeometry& laser, const ScanPoints& scan,
                       const Eigen::Vector2d& centre_m, const Eigen::Vector2d* others,
                       int other_count, const BodyTrackerParams& p, BeamWindow& w);

// One particle's ellipse, prepared for the ray loop (all in the body's scaled frame, where the
// ellipse is the unit circle): A(u) = axx·ux² + ayy·uy² + axy·2uxuy, B(u) = bx·ux + by·uy, and
// C = |laser position|² − 1, so that a ray t ≥ 0 hits where A t² + 2B t + C = 0.
struct EllipseRays {
  float axx, ayy, axy, bx, by, c;
  float ox, oy, cb, sb, ca, sa;  // the laser, and the rotation and scaling into that frame
};

class BeamModel {
 public:
  explicit BeamModel(const BodyTrackerParams& p);

  // The ellipse (semi-axes of the params) at (x, y), facing (cos θ, sin θ), seen from the laser.
  EllipseRays prepare(double x_m, double y_m, double cos_t, double sin_t, double laser_x_m,
                      double laser_y_m) const;
  // Σ of the window's ray terms (m²).
  float cost(const BeamWindow& w, const EllipseRays& e) const;
  // log-likelihood of a cost: −independent_rays · cost / body_rays / (2σ²) (docs/tracking.md).
  double log_likelihood(const BeamWindow& w, float cost) const;

  // The expected range of one ray (m; +inf when it misses): tests check the ray cast with it.
  static double expected_range(const EllipseRays& e, double ux, double uy);

 private:
  float clip2_, negative_weight_, inv_a2_, inv_b2_;
  double inv_b_, inv_a_, scale_;
};

}  // namespace eyecontact
