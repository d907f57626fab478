#include "eyecontact/tracking/body_filter.hpp"

#include <algorithm>
#include <cmath>

#include "eyecontact/core/random.hpp"

namespace eyecontact {

namespace {
// Fewer unoccluded evaluation points than this do not constrain (x, y, θ): three points of an
// ellipse arc still leave it free to slide.
constexpr int kMinVisiblePoints = 3;
// Updates after a birth during which particles fold onto the birth's half circle (facing the
// laser), not onto the cloud's axis: about what the cloud takes to gather (1 s at 10 Hz).
constexpr int kBirthFoldUpdates = 10;

// (cos, sin) of a small turn δ by its Taylor series (|δ| ≤ 1.2 rad: ω ≤ 120°/s over the longest
// 0.5 s step plus noise; error < 1e-6 there, < 1e-12 for a usual step of a few degrees).
void small_turn(double d, double& c, double& s) {
  const double d2 = d * d;
  s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
  c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// The paper's likelihood α (§4.2), for the estimate

EllipseLikelihood::EllipseLikelihood(const BodyTrackerParams& p)
    : sigma_d_m2_(p.sigma_d_m2),
      occlusion_tol_m_(p.occlusion_tolerance_m),
      occluded_d_m_(p.occluded_point_distance_m),
      min_incidence_cos2_(p.min_incidence_cos * p.min_incidence_cos),
      saturation_m2_(p.alpha_saturation_m * p.alpha_saturation_m),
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
  // owner distance of the ray segment, in front of the point.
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
                                    int first_step, int last_step,
                                    const Eigen::Vector2d* others, int other_count, int& visible,
                                    double& d_max_m) const {
  const double ct = std::cos(theta_rad);
  const double st = std::sin(theta_rad);
  const double lx = laser.pose().x_m;
  const double ly = laser.pose().y_m;
  const int s0 = std::max(first_step, scan.first_step);
  const int s1 = std::min(last_step, scan.last_step);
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
    // them and says nothing about this body. It is skipped like a back-facing point.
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
    // The nearest scan point among the window's steps (a few dozen).
    double d2 = saturation_m2_;
    for (int s = s0; s <= s1; ++s) {
      const int idx = scan.index_by_step[static_cast<std::size_t>(s)];
      if (idx < 0) continue;
      const Eigen::Vector2d& q = scan.room_m[static_cast<std::size_t>(idx)];
      d2 = std::min(d2, (q.x() - px) * (q.x() - px) + (q.y() - py) * (q.y() - py));
    }
    d2_max = std::max(d2_max, d2);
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
// KLD-sampling's bins

KldBins::KldBins(int max_particles) {
  std::size_t size = 64;
  while (size < 2 * static_cast<std::size_t>(std::max(1, max_particles))) size *= 2;
  keys_.assign(size, 0);
  generation_.assign(size, 0);
  mask_ = size - 1;
}

void KldBins::clear() {
  count_ = 0;
  if (++current_ == 0) {  // wrapped after 4 billion clears: start over
    std::fill(generation_.begin(), generation_.end(), 0u);
    current_ = 1;
  }
}

void KldBins::insert(std::uint64_t key) {
  std::size_t i = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
  for (;;) {
    if (generation_[i] != current_) {
      generation_[i] = current_;
      keys_[i] = key;
      ++count_;
      return;
    }
    if (keys_[i] == key) return;
    i = (i + 1) & mask_;  // at most max_particles keys in 2·max slots: a free one exists
  }
}

// ---------------------------------------------------------------------------------------------
// Particle filter

BodyParticleFilter::BodyParticleFilter(const BodyTrackerParams& p)
    : p_(p),
      beams_(p),
      alpha_(p),
      n_max_(std::max(1, p.particles)),
      n_min_(std::clamp(p.min_particles, 1, std::max(1, p.particles))),
      n_(n_max_),
      particles_(Particles::Zero(7, n_max_)),
      scratch_(Particles::Zero(7, n_max_)),
      log_w_(Eigen::VectorXd::Zero(n_max_)),
      w_(Eigen::VectorXd::Constant(n_max_, 1.0 / n_max_)),
      bins_(n_max_) {
  NormalTable::get();  // the process's table, made now rather than in the first update
}

void BodyParticleFilter::init(double x_m, double y_m, const Eigen::Vector2d& laser_xy,
                              Xoshiro256& rng) {
  const double to_laser = std::atan2(laser_xy.y() - y_m, laser_xy.x() - x_m);
  const NormalTable& normal = NormalTable::get();
  n_ = n_max_;
  for (int i = 0; i < n_; ++i) {
    float zx = 0.0F, zy = 0.0F;
    normal.draw2(rng, zx, zy);
    // θ uniform over the half circle facing the laser: 32 bits of one draw.
    const double u = static_cast<double>(rng() >> 32) * 0x1.0p-32;
    const double theta = to_laser + (u - 0.5) * kPi;
    particles_(kX, i) = x_m + p_.birth_position_spread_m * zx;
    particles_(kY, i) = y_m + p_.birth_position_spread_m * zy;
    particles_(kCos, i) = std::cos(theta);
    particles_(kSin, i) = std::sin(theta);
    particles_(kVx, i) = 0.0;
    particles_(kVy, i) = 0.0;
    particles_(kOmega, i) = 0.0;
  }
  log_w_.head(n_).setZero();
  w_.head(n_).setConstant(1.0 / n_);
  estimate_ = BodyState{x_m, y_m, to_laser, 0.0, 0.0, 0.0};
  est_cos_ = birth_cos_ = std::cos(to_laser);
  est_sin_ = birth_sin_ = std::sin(to_laser);
  backwards_scans_ = 0;
  updates_since_birth_ = 0;
}

void BodyParticleFilter::predict(double dt_s, Xoshiro256& rng) {
  // Constant velocity with damping: a seated or slowly walking person keeps moving the way they
  // moved, and stops when nothing says otherwise. Random accelerations cover starts and turns.
  const NormalTable& normal = NormalTable::get();
  const double damp = std::exp(-dt_s / p_.velocity_damping_tau_s);
  const double sv = p_.accel_noise_m_s2 * dt_s;
  const double sw = p_.angular_accel_noise_rad_s2 * dt_s;
  const double w_max = p_.max_turn_rate_rad_s;
  for (int i = 0; i < n_; ++i) {
    float z[6];
    normal.draw2(rng, z[0], z[1]);
    normal.draw2(rng, z[2], z[3]);
    normal.draw2(rng, z[4], z[5]);
    auto s = particles_.col(i);
    s(kVx) = damp * s(kVx) + sv * z[0];
    s(kVy) = damp * s(kVy) + sv * z[1];
    s(kOmega) = std::clamp(damp * s(kOmega) + sw * z[2], -w_max, w_max);
    s(kX) += s(kVx) * dt_s + p_.position_noise_m * z[3];
    s(kY) += s(kVy) * dt_s + p_.position_noise_m * z[4];
    double dc = 1.0, ds = 0.0;
    small_turn(s(kOmega) * dt_s + p_.angle_noise_rad * z[5], dc, ds);
    const double c = s(kCos) * dc - s(kSin) * ds;
    const double sn = s(kSin) * dc + s(kCos) * ds;
    // Back onto the unit circle (first order: |(c, s)| is within 1e-6 of 1 here).
    const double fix = 1.5 - 0.5 * (c * c + sn * sn);
    s(kCos) = c * fix;
    s(kSin) = sn * fix;
  }
}

BodyFilterStep BodyParticleFilter::update(double dt_s, const LaserGeometry& laser,
                                          const ScanPoints& scan, const BeamWindow& window,
                                          const Eigen::Vector2d* others, int other_count,
                                          Xoshiro256& rng) {
  // The heading of the motion, from the cloud's velocity before this step.
  const double vx = estimate_.vx_m_s, vy = estimate_.vy_m_s;
  const double speed2 = vx * vx + vy * vy;
  const double v0 = p_.heading_speed_m_s;
  const double kappa = speed2 / (speed2 + v0 * v0) /
                       (p_.heading_sigma_rad * p_.heading_sigma_rad);
  const double speed = std::sqrt(speed2);
  const double hx = speed > 1e-9 ? vx / speed : 1.0, hy = speed > 1e-9 ? vy / speed : 0.0;

  predict(dt_s, rng);
  if (updates_since_birth_ < kBirthFoldUpdates) ++updates_since_birth_;
  BodyFilterStep step;
  step.particles = n_;
  const double lx = laser.pose().x_m, ly = laser.pose().y_m;
  const double sep = p_.min_separation_m;
  const double sep2 = sep * sep;
  const double inv_sep_sigma2 = 1.0 / (p_.separation_sigma_m * p_.separation_sigma_m);
  for (int i = 0; i < n_; ++i) {
    const double x = particles_(kX, i), y = particles_(kY, i);
    const double c = particles_(kCos, i), s = particles_(kSin, i);
    const EllipseRays e = beams_.prepare(x, y, c, s, lx, ly);
    double lw = beams_.log_likelihood(window, beams_.cost(window, e));
    // A walking person faces where they go: κ(v)·(cos(θ − heading) − 1).
    lw += kappa * (c * hx + s * hy - 1.0);
    // Exclusion: two bodies cannot overlap, so a particle on top of another track is unlikely.
    // Keeps two tracks from collapsing onto one person when they pass close.
    for (int o = 0; o < other_count; ++o) {
      const double dx = x - others[o].x(), dy = y - others[o].y();
      const double d2 = dx * dx + dy * dy;
      if (d2 < sep2) {
        const double d = std::sqrt(d2);
        lw -= (sep - d) * (sep - d) * inv_sep_sigma2;
      }
    }
    log_w_(i) += lw;
  }
  // Normalise in the log domain: the weights of a poor cloud underflow a double.
  auto lw = log_w_.head(n_);
  auto w = w_.head(n_);
  const double m = lw.maxCoeff();
  w = (lw.array() - m).exp();
  w /= w.sum();
  step.ess = 1.0 / w.squaredNorm();
  estimate_and_fold();
  // Front from back by motion: walking on with the back ahead for a few scans is the same ellipse
  // turned by π.
  if (speed > p_.heading_flip_speed_m_s && est_cos_ * hx + est_sin_ * hy < 0.0) {
    if (++backwards_scans_ >= p_.heading_flip_scans) {
      flip();
      step.flipped_by_motion = true;
      backwards_scans_ = 0;
    }
  } else {
    backwards_scans_ = 0;
  }
  {
    int visible = 0;
    double d_max = 0.0;
    const double la = alpha_.log_alpha(estimate_.x_m, estimate_.y_m, estimate_.theta_rad, laser,
                                       scan, window.first_step, window.last_step, others,
                                       other_count, visible, d_max);
    step.alpha = std::exp(la);
    step.d_max_m = d_max;
    step.visible_points = visible;
    step.occluded = visible < kMinVisiblePoints;
  }
  if (step.ess < p_.resample_ess_fraction * n_) {
    // KLD-sampling (Fox 2003) counts the bins of the predicted particles (weighing moved none of
    // them): the spread the motion model left before this scan's evidence, which is what the
    // resampled set must cover.
    const int n_next = std::clamp(kld_required(count_bins()), n_min_, n_max_);
    resample_systematic(n_next, static_cast<double>(rng() >> 11) * 0x1.0p-53);
    step.resampled = true;
  } else {
    lw = w.array().log();  // keep the normalised weights for the next product
  }
  return step;
}

void BodyParticleFilter::estimate_and_fold() {
  // Axis of the cloud modulo π (mean of 2θ: sin 2θ = 2sc, cos 2θ = c² − s²), then the direction
  // on that axis nearest the previous estimate: continuity decides front from back. Particles
  // more than 90° from it are folded by π — same ellipse, same likelihood — so the cloud never
  // splits into two opposite modes and θ never jumps by 180°.
  double s2 = 0.0, c2 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double c = particles_(kCos, i), s = particles_(kSin, i);
    s2 += w_(i) * 2.0 * s * c;
    c2 += w_(i) * (c * c - s * s);
  }
  const double axis = 0.5 * std::atan2(s2, c2);
  double ax = std::cos(axis), ay = std::sin(axis);
  if (ax * est_cos_ + ay * est_sin_ < 0.0) {
    ax = -ax;
    ay = -ay;
  }
  // Right after a birth the cloud still spans the half circle and its axis means little: fold
  // onto the birth's prior (facing the laser) instead, or a person born turned 55° away could be
  // folded onto the far side of a wrong axis and kept there by continuity.
  if (updates_since_birth_ < kBirthFoldUpdates) {
    ax = birth_cos_;
    ay = birth_sin_;
  }
  double s = 0.0, c = 0.0;
  BodyState e{};
  for (int i = 0; i < n_; ++i) {
    double& pc = particles_(kCos, i);
    double& ps = particles_(kSin, i);
    if (pc * ax + ps * ay < 0.0) {
      pc = -pc;
      ps = -ps;
    }
    const double wi = w_(i);
    c += wi * pc;
    s += wi * ps;
    e.x_m += wi * particles_(kX, i);
    e.y_m += wi * particles_(kY, i);
    e.vx_m_s += wi * particles_(kVx, i);
    e.vy_m_s += wi * particles_(kVy, i);
    e.omega_rad_s += wi * particles_(kOmega, i);
  }
  e.theta_rad = std::atan2(s, c);
  const double norm = std::hypot(c, s);
  if (norm > 1e-12) {
    est_cos_ = c / norm;
    est_sin_ = s / norm;
  }
  estimate_ = e;
}

int BodyParticleFilter::kld_required(int bins) const {
  // Fox (2003): n = (k − 1)/(2ε) · (1 − 2/(9(k − 1)) + sqrt(2/(9(k − 1)))·z)³.
  if (bins <= 1) return n_min_;
  const double k1 = bins - 1;
  const double t = 2.0 / (9.0 * k1);
  const double f = 1.0 - t + std::sqrt(t) * p_.kld_z;
  const double n = k1 / (2.0 * p_.kld_epsilon) * f * f * f;
  return n >= n_max_ ? n_max_ : static_cast<int>(std::ceil(n));
}

int BodyParticleFilter::count_bins() {
  // Bins of x, y on a kld_bin_m grid and of θ by its unit vector on a grid of kld_bin_rad (about
  // that many radians of arc per cell).
  bins_.clear();
  const double inv_xy = 1.0 / p_.kld_bin_m, inv_t = 1.0 / p_.kld_bin_rad;
  constexpr double kShift = 1 << 20;  // keeps the cell indices positive: floor by truncation
  auto cell = [&](double v, double inv) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(v * inv + kShift)) & 0xFFFFF;
  };
  for (int j = 0; j < n_; ++j) {
    const std::uint64_t key = cell(particles_(kX, j), inv_xy) |
                              cell(particles_(kY, j), inv_xy) << 20 |
                              (cell(particles_(kCos, j), inv_t) & 0x3FF) << 40 |
                              (cell(particles_(kSin, j), inv_t) & 0x3FF) << 50;
    bins_.insert(key);
  }
  return bins_.count();
}

void BodyParticleFilter::resample_systematic(int n_new, double offset) {
  // Low-variance (systematic) resampling: one uniform offset, n_new evenly spaced pointers.
  double cum = w_(0);
  int j = 0;
  for (int i = 0; i < n_new; ++i) {
    const double target = (offset + i) / n_new;
    while (target > cum && j < n_ - 1) cum += w_(++j);
    scratch_.col(i) = particles_.col(j);
  }
  particles_.swap(scratch_);
  n_ = n_new;
  log_w_.head(n_).setZero();
  w_.head(n_).setConstant(1.0 / n_);
}

void BodyParticleFilter::flip() {
  for (int i = 0; i < n_; ++i) {
    particles_(kCos, i) = -particles_(kCos, i);
    particles_(kSin, i) = -particles_(kSin, i);
  }
  estimate_.theta_rad = wrap_angle(estimate_.theta_rad + kPi);
  est_cos_ = -est_cos_;
  est_sin_ = -est_sin_;
}

bool BodyParticleFilter::apply_heading_hint(double yaw_rad) {
  // The head yaw tells front from back (the ellipse cannot): a body facing more than 90° away
  // from where the face looks is the same ellipse turned by π.
  if (std::abs(angle_diff(estimate_.theta_rad, yaw_rad)) <= 0.5 * kPi) return false;
  flip();
  return true;
}

}  // namespace eyecontact
