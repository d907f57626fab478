#pragma once
// BTM step 3: the particle filter of one person (paper §4.2, after [15]). State per particle:
// ellipse centre (x, y), orientation θ (the direction the chest faces, along the b semi-axis),
// and velocities (vx, vy, ω). The likelihood of a particle is the paper's
//   α = exp(−d_max² / σ_d),
// d_max the largest distance from a *visible* evaluation point of its contour to the nearest scan
// point (a distance-image lookup). Sizes are fixed at construction; update() does not allocate.
//
// Orientation: the ellipse is symmetric under θ → θ + π, so the contour cannot tell front from
// back. The filter keeps θ on one side by continuity (bounded turn rate, and every step the few
// particles that strayed more than 90° from the cloud's axis are folded back by π, which leaves
// their likelihood unchanged); a head-yaw hint flips the whole cloud when it disagrees.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "eyecontact/tracking/body_tracker_params.hpp"
#include "eyecontact/tracking/distance_image.hpp"
#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact {

struct BodyState {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  double vx_m_s = 0.0, vy_m_s = 0.0, omega_rad_s = 0.0;
};

// What one update produced (for logs, tests and the track manager).
struct BodyFilterStep {
  double ess = 0.0;            // effective sample size before resampling, 1..N
  bool resampled = false;
  bool occluded = false;       // fewer than 3 evaluation points of the estimate observable
  double alpha = 0.0;          // α of the estimate (the mean state)
  double d_max_m = 0.0;        // its d_max
  int visible_points = 0;      // its visible, unoccluded evaluation points
};

// The visible-contour likelihood, shared by the filter and tests.
class EllipseLikelihood {
 public:
  explicit EllipseLikelihood(const BodyTrackerParams& p);
  // log α of an ellipse at (x, y, θ). `others` are the centres of the other tracks (their returns
  // may occlude this body). visible = unoccluded evaluation points used; with fewer than 3
  // (outside the sector or hidden) d_max is at least occluded_point_distance_m.
  double log_alpha(double x_m, double y_m, double theta_rad, const LaserGeometry& laser,
                   const ScanPoints& scan, const DistanceImage& image,
                   const Eigen::Vector2d* others, int other_count, int& visible,
                   double& d_max_m) const;

 private:
  bool ray_passes_near(double rx, double ry, double ray2, double lx, double ly,
                       const Eigen::Vector2d* others, int other_count) const;

  struct ContourPoint {
    double fx, fy;    // evaluation point in the body frame (x forward along b, y left along a)
    double nfx, nfy;  // its outward normal (unnormalised) in the body frame
    double n2;        // |normal|²
  };
  std::vector<ContourPoint> points_;
  double sigma_d_m2_, occlusion_tol_m_, occluded_d_m_, min_incidence_cos2_;
  double owner_r2_;  // a return within this (squared) of another track's centre is its
};

class BodyParticleFilter {
 public:
  using Particles = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows: x y θ vx vy ω
  enum Row : int { kX = 0, kY, kTheta, kVx, kVy, kOmega };

  explicit BodyParticleFilter(const BodyTrackerParams& p);

  // Birth: particles around (x, y), θ spread over the half circle that faces the laser (paper
  // has no rule here; a person who walks up to the robot faces it).
  void init(double x_m, double y_m, const Eigen::Vector2d& laser_xy, std::mt19937_64& rng);

  // One scan: predict over dt_s, weight, estimate, resample if ESS is low. `others` are the
  // centres of the other tracks (exclusion: bodies do not overlap).
  BodyFilterStep update(double dt_s, const LaserGeometry& laser, const ScanPoints& scan,
                        const DistanceImage& image, const Eigen::Vector2d* others,
                        int other_count, std::mt19937_64& rng);

  // A head-yaw hint (room frame): when the cloud faces more than 90° away from it, flip by π.
  // Returns true when it flipped.
  bool apply_heading_hint(double yaw_rad);

  const BodyState& estimate() const { return estimate_; }
  const Particles& particles() const { return particles_; }
  int size() const { return n_; }

 private:
  void predict(double dt_s, std::mt19937_64& rng);
  void estimate_and_fold();
  void resample_systematic(std::mt19937_64& rng);

  BodyTrackerParams p_;
  EllipseLikelihood likelihood_;
  int n_;
  Particles particles_, scratch_;
  Eigen::VectorXd log_w_, w_;
  BodyState estimate_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace eyecontact
