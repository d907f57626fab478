#include "eyecontact/tracking/body_filter.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact {

namespace {
// Fewer unoccluded evaluation points than this do not constrain (x, y, θ): three points of an
// ellipse arc still leave it free to slide.
constexpr int kMinVisiblePoints = 3;
}  // namespace

// ---------------------------------------------------------------------------------------------
// Likelihood (paper §4.2)

EllipseLikelihood::EllipseLikelihood(const BodyTrackerParams& p)
    : sigma_d_m2_(p.sigma_d_m2),
      occlusion_tol_m_(p.occlusion_tolerance_m),
      occluded_d_m_(p.occluded_point_distance_m),
      min_incidence_cos2_(p.min_incidence_cos * p.min_incidence_cos),
      owner_r2_((p.shoulder_semi_axis_m + p.explained_margin_m) *
                (p.shoulder_semi_axis_m + p.explained_margin_m)) {
  const int k = std::max(4, p.evaluation_points);
  const double a = p.shoulder_semi_axis_m, b = p.depth_semi_axis_m;
  points_.resize(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    const double t = 2.0 * kPi * i / k;
    ContourPoint& c = points_[static_cast<std::size_t>(i)];
    // Body frame: forward (θ) along b, left along a (the shoulders).
    c.fx = b * std::cos(t);
    c.fy = a * std::sin(t);
    // Outward normal of (fx/b)² + (fy/a)² = 1 is (fx/b², fy/a²), i.e. (cos t / b, sin t / a).
    c.nfx = std::cos(t) / b;
    c.nfy = std::sin(t) / a;
    c.n2 = c.nfx * c.nfx + c.nfy * c.nfy;  // invariant under rotation
  }
}

bool EllipseLikelihood::ray_passes_near(double rx, double ry, double ray2, double lx, double ly,
                                        const Eigen::Vector2d* others, int other_count) const {
  // Could another body stand between the laser and this point? Only if its centre lies within
  // owner distance of the ray segment, in front of the point. Saves the bearing (atan2) lookup
  // for every other evaluation point.
  for (int o = 0; o < other_count; ++o) {
    const double ox = others[o].x() - lx, oy = others[o].y() - ly;
    const double along = ox * rx + oy * ry;  // |o|·|r|·cos
    if (along <= 0.0 || along > ray2) continue;  // behind the laser, or beyond the point
    const double perp2 = ox * ox + oy * oy - along * along / ray2;
    if (perp2 < owner_r2_) return true;
  }
  return false;
}

double EllipseLikelihood::log_alpha(double x_m, double y_m, double theta_rad,
                                    const LaserGeometry& laser, const ScanPoints& scan,
                                    const DistanceImage& image,
                                    const Eigen::Vector2d* others, int other_count, int& visible,
                                    double& d_max_m) const {
  const double ct = std::cos(theta_rad);
  const double st = std::sin(theta_rad);
  const double lx = laser.pose.x_m;
  const double ly = laser.pose.y_m;
  double d2_max = 0.0;
  int used = 0;
  for (const ContourPoint& c : points_) {
    const double px = x_m + ct * c.fx - st * c.fy;
    const double py = y_m + st * c.fx + ct * c.fy;
    const double nx = ct * c.nfx - st * c.nfy;
    const double ny = st * c.nfx + ct * c.nfy;
    const double rx = px - lx;
    const double ry = py - ly;
    // Paper §4.2: only the contour that faces the laser is observed; a point is visible when the
    // inner product of its normal and the ray from the laser is negative.
    const double dot = nx * rx + ny * ry;
    if (dot >= 0.0) continue;
    const double ray2 = rx * rx + ry * ry;
    if (dot * dot < min_incidence_cos2_ * ray2 * c.n2) continue;  // grazing
    if (!scan.in_sector(px, py)) continue;  // outside the scanned sector: not observable
    // Not in the paper: a point behind a nearer return of another tracked person is occluded by
    // them and says nothing about this body; its lookup would kill a track that walks behind
    // someone. It is skipped like a back-facing point.
    if (other_count > 0 && ray_passes_near(rx, ry, ray2, lx, ly, others, other_count)) {
      const int step = laser.step_of(Eigen::Vector2d(px, py));
      const double r_meas = scan.range_at(step);
      if (r_meas > 0.0 && r_meas < std::sqrt(ray2) - occlusion_tol_m_) {
        const int idx = scan.index_by_step[static_cast<std::size_t>(step)];
        bool by_other = false;
        if (idx >= 0) {
          const Eigen::Vector2d& q = scan.room_m[static_cast<std::size_t>(idx)];
          for (int o = 0; o < other_count && !by_other; ++o) {
            by_other = (q - others[o]).squaredNorm() < owner_r2_;
          }
        }
        if (by_other) continue;
      }
    }
    d2_max = std::max(d2_max, image.lookup_squared(px, py));
    ++used;
  }
  visible = used;
  // Too little of the contour in view (hidden, or outside the sector): a fixed, fair distance,
  // so hiding behind someone never scores better than a good fit and the track coasts.
  if (used < kMinVisiblePoints) d2_max = std::max(d2_max, occluded_d_m_ * occluded_d_m_);
  d_max_m = std::sqrt(d2_max);
  return -d2_max / sigma_d_m2_;  // log of α = exp(−d_max²/σ_d)
}

// ---------------------------------------------------------------------------------------------
// Particle filter

BodyParticleFilter::BodyParticleFilter(const BodyTrackerParams& p)
    : p_(p),
      likelihood_(p),
      n_(std::max(1, p.particles)),
      particles_(Particles::Zero(6, n_)),
      scratch_(Particles::Zero(6, n_)),
      log_w_(Eigen::VectorXd::Zero(n_)),
      w_(Eigen::VectorXd::Constant(n_, 1.0 / n_)) {}

void BodyParticleFilter::init(double x_m, double y_m, const Eigen::Vector2d& laser_xy,
                              std::mt19937_64& rng) {
  const double to_laser = std::atan2(laser_xy.y() - y_m, laser_xy.x() - x_m);
  std::uniform_real_distribution<double> half_circle(-0.5 * kPi, 0.5 * kPi);
  for (int i = 0; i < n_; ++i) {
    particles_(kX, i) = x_m + p_.birth_position_spread_m * gauss_(rng);
    particles_(kY, i) = y_m + p_.birth_position_spread_m * gauss_(rng);
    particles_(kTheta, i) = wrap_angle(to_laser + half_circle(rng));
    particles_(kVx, i) = 0.0;
    particles_(kVy, i) = 0.0;
    particles_(kOmega, i) = 0.0;
  }
  log_w_.setZero();
  w_.setConstant(1.0 / n_);
  estimate_ = BodyState{x_m, y_m, to_laser, 0.0, 0.0, 0.0};
}

void BodyParticleFilter::predict(double dt_s, std::mt19937_64& rng) {
  // Constant velocity with damping: a seated or slowly walking person keeps moving the way they
  // moved, and stops when nothing says otherwise. Random accelerations cover starts and turns.
  const double damp = std::exp(-dt_s / p_.velocity_damping_tau_s);
  const double sv = p_.accel_noise_m_s2 * dt_s;
  const double sw = p_.angular_accel_noise_rad_s2 * dt_s;
  for (int i = 0; i < n_; ++i) {
    auto s = particles_.col(i);
    s(kVx) = damp * s(kVx) + sv * gauss_(rng);
    s(kVy) = damp * s(kVy) + sv * gauss_(rng);
    s(kOmega) = std::clamp(damp * s(kOmega) + sw * gauss_(rng), -p_.max_turn_rate_rad_s,
                           p_.max_turn_rate_rad_s);
    s(kX) += s(kVx) * dt_s + p_.position_noise_m * gauss_(rng);
    s(kY) += s(kVy) * dt_s + p_.position_noise_m * gauss_(rng);
    s(kTheta) = wrap_angle(s(kTheta) + s(kOmega) * dt_s + p_.angle_noise_rad * gauss_(rng));
  }
}

BodyFilterStep BodyParticleFilter::update(double dt_s, const LaserGeometry& laser,
                                          const ScanPoints& scan, const DistanceImage& image,
                                          const Eigen::Vector2d* others, int other_count,
                                          std::mt19937_64& rng) {
  predict(dt_s, rng);
  const double sep = p_.min_separation_m;
  const double inv_sep_sigma2 = 1.0 / (p_.separation_sigma_m * p_.separation_sigma_m);
  for (int i = 0; i < n_; ++i) {
    int visible = 0;
    double d_max = 0.0;
    double lw = likelihood_.log_alpha(particles_(kX, i), particles_(kY, i), particles_(kTheta, i),
                                      laser, scan, image, others, other_count, visible, d_max);
    // Exclusion: two bodies cannot overlap, so a particle on top of another track is unlikely.
    // Keeps two tracks from collapsing onto one person when they pass close.
    for (int o = 0; o < other_count; ++o) {
      const double d = std::hypot(particles_(kX, i) - others[o].x(),
                                  particles_(kY, i) - others[o].y());
      if (d < sep) lw -= (sep - d) * (sep - d) * inv_sep_sigma2;
    }
    log_w_(i) += lw;
  }
  // Normalise in the log domain: α of a poor cloud underflows a double.
  const double m = log_w_.maxCoeff();
  w_ = (log_w_.array() - m).exp();
  w_ /= w_.sum();
  BodyFilterStep step;
  step.ess = 1.0 / w_.squaredNorm();
  estimate_and_fold();
  {
    int visible = 0;
    double d_max = 0.0;
    const double la = likelihood_.log_alpha(estimate_.x_m, estimate_.y_m, estimate_.theta_rad,
                                            laser, scan, image, others, other_count, visible,
                                            d_max);
    step.alpha = std::exp(la);
    step.d_max_m = d_max;
    step.visible_points = visible;
    step.occluded = visible < kMinVisiblePoints;
  }
  if (step.ess < p_.resample_ess_fraction * n_) {
    resample_systematic(rng);
    step.resampled = true;
  } else {
    log_w_ = w_.array().log();  // keep the normalised weights for the next product
  }
  return step;
}

void BodyParticleFilter::estimate_and_fold() {
  // Axis of the cloud modulo π (mean of 2θ), then the direction on that axis nearest the previous
  // estimate: continuity decides front from back. Particles more than 90° from it are folded by
  // π — same ellipse, same likelihood — so the cloud never splits into two opposite modes and θ
  // never jumps by 180°.
  double s2 = 0.0, c2 = 0.0;
  for (int i = 0; i < n_; ++i) {
    s2 += w_(i) * std::sin(2.0 * particles_(kTheta, i));
    c2 += w_(i) * std::cos(2.0 * particles_(kTheta, i));
  }
  double axis = 0.5 * std::atan2(s2, c2);
  if (std::abs(angle_diff(axis, estimate_.theta_rad)) > 0.5 * kPi) axis = wrap_angle(axis + kPi);
  double s = 0.0, c = 0.0;
  BodyState e{};
  for (int i = 0; i < n_; ++i) {
    double& t = particles_(kTheta, i);
    if (std::abs(angle_diff(t, axis)) > 0.5 * kPi) t = wrap_angle(t + kPi);
    const double wi = w_(i);
    s += wi * std::sin(t);
    c += wi * std::cos(t);
    e.x_m += wi * particles_(kX, i);
    e.y_m += wi * particles_(kY, i);
    e.vx_m_s += wi * particles_(kVx, i);
    e.vy_m_s += wi * particles_(kVy, i);
    e.omega_rad_s += wi * particles_(kOmega, i);
  }
  e.theta_rad = std::atan2(s, c);
  estimate_ = e;
}

void BodyParticleFilter::resample_systematic(std::mt19937_64& rng) {
  // Low-variance (systematic) resampling: one uniform offset, N evenly spaced pointers.
  std::uniform_real_distribution<double> u01(0.0, 1.0 / n_);
  const double r = u01(rng);
  double cum = w_(0);
  int j = 0;
  for (int i = 0; i < n_; ++i) {
    const double target = r + static_cast<double>(i) / n_;
    while (target > cum && j < n_ - 1) cum += w_(++j);
    scratch_.col(i) = particles_.col(j);
  }
  particles_.swap(scratch_);
  log_w_.setZero();
  w_.setConstant(1.0 / n_);
}

bool BodyParticleFilter::apply_heading_hint(double yaw_rad) {
  // The head yaw tells front from back (the ellipse cannot): a body facing more than 90° away
  // from where the face looks is the same ellipse turned by π.
  if (std::abs(angle_diff(estimate_.theta_rad, yaw_rad)) <= 0.5 * kPi) return false;
  for (int i = 0; i < n_; ++i) particles_(kTheta, i) = wrap_angle(particles_(kTheta, i) + kPi);
  estimate_.theta_rad = wrap_angle(estimate_.theta_rad + kPi);
  return true;
}

}  // namespace eyecontact
