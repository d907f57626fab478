#include "eyecontact/tracking/beam_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eyecontact {

void build_beam_window(const LaserGeometry& laser, const ScanPoints& scan,
                       const Eigen::Vector2d& centre_m, const Eigen::Vector2d* others,
                       int other_count, const BodyTrackerParams& p, BeamWindow& w) {
  w.count = 0;
  w.body_rays = 0;
  w.body_count = 0;
  w.first_step = 0;
  w.last_step = -1;
  w.stride = 1;
  const Pose2& pose = laser.pose();
  const double rho = std::hypot(centre_m.x() - pose.x_m, centre_m.y() - pose.y_m);
  const double reach = p.shoulder_semi_axis_m + p.beam_window_margin_m;
  if (scan.last_step >= scan.first_step) {
    const int centre_step = laser.step_of(centre_m);
    const double half = rho > reach ? std::asin(reach / rho) : 0.5 * kPi;
    const int ds = static_cast<int>(std::ceil(half / laser.rad_per_step()));
    w.first_step = std::max(scan.first_step, centre_step - ds);
    w.last_step = std::min(scan.last_step, centre_step + ds);
  }
  // The body rays first, then the others, each group padded to whole blocks: a block computes
  // only its group's term.
  std::array<int, BeamWindow::kMaxBeams> other_steps{};
  int other_n = 0;
  auto put = [&](int s, double r, bool body) {
    const auto j = static_cast<std::size_t>(w.count++);
    const double ux = laser.dir_x(s), uy = laser.dir_y(s);
    w.ux[j] = static_cast<float>(ux);
    w.uy[j] = static_cast<float>(uy);
    w.range_m[j] = r > 0.0 ? static_cast<float>(r) : -1.0F;
    w.qx[j] = static_cast<float>(std::max(r, 0.0) * ux);
    w.qy[j] = static_cast<float>(std::max(r, 0.0) * uy);
    w.body[j] = body ? 1.0F : 0.0F;
  };
  auto pad = [&] {
    while (w.count % BeamWindow::kLanes != 0) {
      const auto j = static_cast<std::size_t>(w.count++);
      w.ux[j] = 1.0F;  // a ray that costs nothing in either group: no return, far from the body
      w.uy[j] = 0.0F;
      w.range_m[j] = -1.0F;
      w.qx[j] = 0.0F;
      w.qy[j] = 0.0F;
      w.body[j] = 0.0F;
    }
  };
  if (w.last_step >= w.first_step) {
    const int span = w.last_step - w.first_step + 1;
    const int max_rays = std::clamp(p.beam_max_rays, BeamWindow::kLanes, BeamWindow::kMaxRays);
    w.stride = (span + max_rays - 1) / max_rays;
    const double support = p.shoulder_semi_axis_m + p.explained_margin_m;
    const double support2 = support * support;
    for (int s = w.first_step, n = 0; s <= w.last_step && n < max_rays; s += w.stride, ++n) {
      const double r = scan.range_at(s);
      bool body = false;
      if (r > 0.0) {
        const double qx = pose.x_m + r * laser.dir_x(s), qy = pose.y_m + r * laser.dir_y(s);
        const double d2 = (qx - centre_m.x()) * (qx - centre_m.x()) +
                          (qy - centre_m.y()) * (qy - centre_m.y());
        body = d2 < support2;
        for (int o = 0; o < other_count && body; ++o) {
          const double ox = qx - others[o].x(), oy = qy - others[o].y();
          body = ox * ox + oy * oy >= d2;  // nearer to another body: theirs
        }
      }
      if (body) {
        put(s, r, true);
        ++w.body_rays;
      } else {
        other_steps[static_cast<std::size_t>(other_n++)] = s;
      }
    }
    pad();
    w.body_count = w.count;
    for (int i = 0; i < other_n; ++i) {
      const int s = other_steps[static_cast<std::size_t>(i)];
      put(s, scan.range_at(s), false);
    }
  }
  pad();
  for (std::size_t j = 0; j < static_cast<std::size_t>(w.count); ++j) {
    w.uxx[j] = w.ux[j] * w.ux[j];
    w.uyy[j] = w.uy[j] * w.uy[j];
    w.uxy2[j] = 2.0F * w.ux[j] * w.uy[j];
  }
}

BeamModel::BeamModel(const BodyTrackerParams& p)
    : clip2_(static_cast<float>(p.beam_clip_m * p.beam_clip_m)),
      negative_weight_(static_cast<float>(p.beam_negative_weight)),
      inv_a2_(static_cast<float>(1.0 / (p.shoulder_semi_axis_m * p.shoulder_semi_axis_m))),
      inv_b2_(static_cast<float>(1.0 / (p.depth_semi_axis_m * p.depth_semi_axis_m))),
      inv_b_(1.0 / p.depth_semi_axis_m),
      inv_a_(1.0 / p.shoulder_semi_axis_m),
      scale_(p.beam_independent_rays / (2.0 * p.beam_sigma_m * p.beam_sigma_m)) {}

EllipseRays BeamModel::prepare(double x_m, double y_m, double cos_t, double sin_t,
                               double laser_x_m, double laser_y_m) const {
  // The laser in the body frame (x forward along b, y left along a), scaled so the ellipse is
  // the unit circle; a ray direction u becomes (cb·ux + sb·uy, −sa·ux + ca·uy).
  const double dx = laser_x_m - x_m, dy = laser_y_m - y_m;
  const double ox = (cos_t * dx + sin_t * dy) * inv_b_;
  const double oy = (-sin_t * dx + cos_t * dy) * inv_a_;
  const double cb = cos_t * inv_b_, sb = sin_t * inv_b_;
  const double ca = cos_t * inv_a_, sa = sin_t * inv_a_;
  EllipseRays e;
  e.axx = static_cast<float>(cb * cb + sa * sa);
  e.ayy = static_cast<float>(sb * sb + ca * ca);
  e.axy = static_cast<float>(cb * sb - sa * ca);
  e.bx = static_cast<float>(ox * cb - oy * sa);
  e.by = static_cast<float>(ox * sb + oy * ca);
  e.c = static_cast<float>(ox * ox + oy * oy - 1.0);
  e.ox = static_cast<float>(ox);
  e.oy = static_cast<float>(oy);
  e.cb = static_cast<float>(cb);
  e.sb = static_cast<float>(sb);
  e.ca = static_cast<float>(ca);
  e.sa = static_cast<float>(sa);
  return e;
}

float BeamModel::cost(const BeamWindow& w, const EllipseRays& e) const {
  // kLanes rays at a time as fixed-size Eigen arrays: Eigen evaluates each line with a SIMD
  // packet (SSE2 on any x86-64, NEON on ARM), whatever the compiler's own vectoriser decides.
  using Block = Eigen::Array<float, BeamWindow::kLanes, 1>;
  using Rays = Eigen::Map<const Block>;
  Block acc = Block::Zero();
  // Body rays: the Sampson distance of the return Q (scaled frame) from the unit circle,
  // (|Q|² − 1) / (2·sqrt(Qx²/b² + Qy²/a²)) in metres. Padding (Q = 0) costs nothing: mine = 0.
  for (int j0 = 0; j0 < w.body_count; j0 += BeamWindow::kLanes) {
    const auto at = static_cast<std::size_t>(j0);
    const Rays qx(&w.qx[at]), qy(&w.qy[at]), mine(&w.body[at]);
    const Block qsx = e.ox + e.cb * qx + e.sb * qy;
    const Block qsy = e.oy + e.ca * qy - e.sa * qx;
    const Block f = qsx.square() + qsy.square() - 1.0F;
    const Block grad2 = 4.0F * (qsx.square() * inv_b2_ + qsy.square() * inv_a2_);
    acc += mine * (f.square() / grad2).min(clip2_);
  }
  // Other rays: cast against the ellipse, A t² + 2B t + C = 0; the chord of a ray whose return
  // lies beyond the ellipse (or that saw nothing). The two conditions (it hits; the return lies
  // beyond) are steep ramps from 0 to 1 built from min and max: no branch, no select.
  for (int j0 = w.body_count; j0 < w.count; j0 += BeamWindow::kLanes) {
    const auto at = static_cast<std::size_t>(j0);
    const Rays ux(&w.ux[at]), uy(&w.uy[at]), uxx(&w.uxx[at]), uyy(&w.uyy[at]);
    const Rays uxy2(&w.uxy2[at]), range(&w.range_m[at]);
    const Block a = e.axx * uxx + e.ayy * uyy + e.axy * uxy2;
    const Block b = e.bx * ux + e.by * uy;
    const Block disc = b.square() - a * e.c;
    const Block inv_a = a.inverse();
    const Block root = disc.max(0.0F).sqrt();
    const Block err = range - (-b - root) * inv_a;  // measured − expected range
    // Beyond: 1 once the return is 1 mm past the ellipse. Hit: 1 once the chord is a fraction of
    // a millimetre (disc, in the scaled frame's units, above 1e-4) and the ellipse is ahead.
    const Block beyond = (err * 1e3F).max(0.0F).min(1.0F);
    const Block hit = (disc * 1e4F).max(0.0F).min(1.0F) * (b * -1e3F).max(0.0F).min(1.0F);
    acc += hit * beyond * negative_weight_ * (2.0F * root * inv_a).square().min(clip2_);
  }
  return acc.sum();
}

double BeamModel::log_likelihood(const BeamWindow& w, float cost) const {
  return -scale_ * static_cast<double>(cost) / std::max(1, w.body_rays);
}

double BeamModel::expected_range(const EllipseRays& e, double ux, double uy) {
  const double a = e.axx * ux * ux + e.ayy * uy * uy + e.axy * 2.0 * ux * uy;
  const double b = e.bx * ux + e.by * uy;
  const double disc = b * b - a * e.c;
  if (disc <= 0.0 || b >= 0.0) return std::numeric_limits<double>::infinity();
  return (-b - std::sqrt(disc)) / a;
}

}  // namespace eyecontact
