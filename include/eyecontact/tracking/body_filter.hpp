#pragma once
// BTM step 3: the particle filter of one person (paper §4.2, after [15]). State per particle:
// ellipse centre (x, y), orientation θ (the direction the chest faces, along the b semi-axis),
// kept as its unit vector (cos θ, sin θ) so that no step needs a trigonometric call per particle,
// and velocities (vx, vy, ω). Weights come from the beam model (beam_model.hpp) and, for a
// walking person, from the heading of the motion; the paper's likelihood
//   α = exp(−d_max² / σ_d),
// d_max the largest distance from a *visible* evaluation point of the contour to the nearest scan
// point, is the track's confidence (computed for the estimate). The number of particles in use
// adapts by KLD-sampling between min_particles and particles. Sizes are fixed at construction;
// update() does not allocate. docs/tracking.md tells the whole model.
//
// Orientation: the ellipse is symmetric under θ → θ + π, so the laser cannot tell front from
// back. The filter keeps θ on one side by continuity (bounded turn rate, and every step the few
// particles that strayed more than 90° from the cloud's axis are folded back by π, which leaves
// their likelihood unchanged); a head-yaw hint, or walking backwards for a few scans, flips the
// whole cloud.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "eyecontact/tracking/beam_model.hpp"
#include "eyecontact/tracking/body_tracker_params.hpp"
#include "eyecontact/core/random.hpp"
#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact {

struct BodyState {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  double vx_m_s = 0.0, vy_m_s = 0.0, omega_rad_s = 0.0;
};

// What one update produced (for logs, tests and the track manager).
struct BodyFilterStep {
  double ess = 0.0;            // effective sample size before resampling, 1..particles
  int particles = 0;           // in use for this update (KLD-sampling sets the next count)
  bool resampled = false;
  bool occluded = false;       // fewer than 3 evaluation points of the estimate observable
  bool flipped_by_motion = false;
  double alpha = 0.0;          // the paper's α of the estimate (the mean state)
  double d_max_m = 0.0;        // its d_max
  int visible_points = 0;      // its visible, unoccluded evaluation points
};

// The paper's visible-contour likelihood α (the track's confidence), shared by the filter and
// tests. The nearest scan point of each evaluation point is searched among the scan's points
// of steps first_step..last_step (the track's beam window).
class EllipseLikelihood {
 public:
  explicit EllipseLikelihood(const BodyTrackerParams& p);
  // log α of an ellipse at (x, y, θ). `others` are the centres of the other tracks (their returns
  // may occlude this body). visible = unoccluded evaluation points used; with fewer than 3
  // (outside the sector or hidden) d_max is at least occluded_point_distance_m.
  double log_alpha(double x_m, double y_m, double theta_rad, const LaserGeometry& laser,
                   const ScanPoints& scan, int first_step, int last_step,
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
  double sigma_d_m2_, occlusion_tol_m_, occluded_d_m_, min_incidence_cos2_, saturation_m2_;
  double owner_r2_;  // a return within this (squared) of another track's centre is its
};

// Occupied bins of KLD-sampling: an open-addressing set sized at construction, emptied in O(1)
// by a generation count.
class KldBins {
 public:
  explicit KldBins(int max_particles);
  void clear();
  void insert(std::uint64_t key);
  int count() const { return count_; }

 private:
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> generation_;
  std::uint32_t current_ = 1;
  std::size_t mask_;
  int count_ = 0;
};

class BodyParticleFilter {
 public:
  using Particles = Eigen::Matrix<double, 7, Eigen::Dynamic>;  // rows: x y cosθ sinθ vx vy ω
  enum Row : int { kX = 0, kY, kCos, kSin, kVx, kVy, kOmega };

  explicit BodyParticleFilter(const BodyTrackerParams& p);

  // Birth: all particles, around (x, y), θ spread over the half circle that faces the laser
  // (the paper has no rule here; a person who walks up to the robot faces it).
  void init(double x_m, double y_m, const Eigen::Vector2d& laser_xy, Xoshiro256& rng);

  // One scan: predict over dt_s, weight over the window's rays, estimate, resample if ESS is low.
  // `others` are the centres of the other tracks (exclusion: bodies do not overlap).
  BodyFilterStep update(double dt_s, const LaserGeometry& laser, const ScanPoints& scan,
                        const BeamWindow& window, const Eigen::Vector2d* others,
                        int other_count, Xoshiro256& rng);

  // A head-yaw hint (room frame): when the cloud faces more than 90° away from it, flip by π.
  // Returns true when it flipped.
  bool apply_heading_hint(double yaw_rad);

  const BodyState& estimate() const { return estimate_; }
  const Particles& particles() const { return particles_; }
  int size() const { return n_; }  // particles in use
  int capacity() const { return n_max_; }
  // The particle count KLD-sampling asks for when the particles fall in k bins.
  int kld_required(int bins) const;

 private:
  void predict(double dt_s, Xoshiro256& rng);
  void estimate_and_fold();
  void flip();
  int count_bins();
  void resample_systematic(int n_new, double offset);

  BodyTrackerParams p_;
  BeamModel beams_;
  EllipseLikelihood alpha_;
  int n_max_, n_min_, n_;
  Particles particles_, scratch_;
  Eigen::VectorXd log_w_, w_;
  BodyState estimate_;
  double est_cos_ = 1.0, est_sin_ = 0.0;
  double birth_cos_ = 1.0, birth_sin_ = 0.0;  // facing the laser, from where the track was born
  int updates_since_birth_ = 0;
  int backwards_scans_ = 0;
  KldBins bins_;
};

}  // namespace eyecontact
