#include "eyecontact/tracking/distance_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eyecontact {

namespace {
// "No point in this column": larger than any squared distance inside the image, small enough that
// the parabola arithmetic below stays exact in double precision.
constexpr double kFar = 1e12;
}  // namespace

DistanceImage::DistanceImage(double cell_m, double half_size_m, double margin_m)
    : cell_m_(cell_m),
      inv_cell_(1.0 / cell_m),
      margin_m_(margin_m),
      margin_m2_(margin_m * margin_m),
      size_(std::max(2, static_cast<int>(std::ceil(2.0 * half_size_m / cell_m)))) {
  const auto cells = static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_);
  seed_.assign(cells, 0);
  cell_d2_.assign(cells, 0.0F);
  d2_m2_.assign(cells, static_cast<float>(margin_m2_));
  f_.assign(static_cast<std::size_t>(size_), 0.0);
  z_.assign(static_cast<std::size_t>(size_) + 1, 0.0);
  v_.assign(static_cast<std::size_t>(size_), 0);
  cols_.assign(static_cast<std::size_t>(size_), 0);
  last_.assign(static_cast<std::size_t>(size_), -1);
}

double DistanceImage::lookup(const Eigen::Vector2d& p_room) const {
  return std::sqrt(lookup_squared(p_room.x(), p_room.y()));
}

void DistanceImage::build(const ScanPoints& points, const Eigen::Vector2d& centre_m) {
  const double half = 0.5 * size_ * cell_m_;
  origin_x_m_ = centre_m.x() - half;
  origin_y_m_ = centre_m.y() - half;
  std::fill(seed_.begin(), seed_.end(), std::uint8_t{0});
  points_inside_ = 0;
  for (std::size_t i = 0; i < points.count; ++i) {
    const double fx = (points.room_m[i].x() - origin_x_m_) * inv_cell_;
    const double fy = (points.room_m[i].y() - origin_y_m_) * inv_cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < size_ && fy < size_)) continue;
    seed_[static_cast<std::size_t>(static_cast<int>(fy) * size_ + static_cast<int>(fx))] = 1;
    ++points_inside_;
  }
  if (points_inside_ == 0) {
    std::fill(d2_m2_.begin(), d2_m2_.end(), static_cast<float>(margin_m2_));
    std::fill(cell_d2_.begin(), cell_d2_.end(), std::numeric_limits<float>::infinity());
    return;
  }
  transform();
}

void DistanceImage::transform() {
  const int n = size_;
  const auto un = static_cast<std::size_t>(n);
  // Pass 1, per column: squared distance (cells²) to the nearest seed in the same column, kFar
  // where the column has none. Two sweeps over the rows (row-major, so the inner loop runs along
  // memory); last_ holds, per column, the row of the last seed seen (−1 = none yet).
  int seeded = 0;
  for (std::size_t c = 0; c < un; ++c) last_[c] = -1;
  for (int r = 0; r < n; ++r) {
    const std::uint8_t* seed = &seed_[static_cast<std::size_t>(r) * un];
    float* g = &cell_d2_[static_cast<std::size_t>(r) * un];
    for (std::size_t c = 0; c < un; ++c) {
      if (seed[c] != 0) last_[c] = r;
      const int d = r - last_[c];
      g[c] = last_[c] < 0 ? static_cast<float>(kFar) : static_cast<float>(d * d);
    }
  }
  for (std::size_t c = 0; c < un; ++c) {
    if (last_[c] >= 0) cols_[static_cast<std::size_t>(seeded++)] = static_cast<int>(c);
    last_[c] = -1;
  }
  for (int r = n - 1; r >= 0; --r) {
    const std::uint8_t* seed = &seed_[static_cast<std::size_t>(r) * un];
    float* g = &cell_d2_[static_cast<std::size_t>(r) * un];
    for (std::size_t c = 0; c < un; ++c) {
      if (seed[c] != 0) last_[c] = r;
      if (last_[c] >= 0) {
        const int d = last_[c] - r;
        g[c] = std::min(g[c], static_cast<float>(d * d));
      }
    }
  }
  // Pass 2, per row: the lower envelope of the parabolas (q − p)² + g(p) over the seeded columns
  // p only (a column without a seed is kFar everywhere and never the minimum), then read it out
  // for every cell q. Exact.
  for (int r = 0; r < n; ++r) {
    float* g = &cell_d2_[static_cast<std::size_t>(r) * un];
    float* out = &d2_m2_[static_cast<std::size_t>(r) * un];
    int k = 0;
    v_[0] = cols_[0];
    f_[0] = g[cols_[0]];
    z_[0] = -std::numeric_limits<double>::infinity();
    z_[1] = std::numeric_limits<double>::infinity();
    for (int i = 1; i < seeded; ++i) {
      const int q = cols_[static_cast<std::size_t>(i)];
      const double fq = g[q];
      double s = 0.0;
      for (;;) {
        const auto uk = static_cast<std::size_t>(k);
        const int p = v_[uk];
        s = ((fq + static_cast<double>(q) * q) - (f_[uk] + static_cast<double>(p) * p)) /
            (2.0 * (q - p));
        if (s > z_[uk]) break;  // z_[0] = −inf ends it at k = 0
        --k;
      }
      ++k;
      const auto uk = static_cast<std::size_t>(k);
      v_[uk] = q;
      f_[uk] = fq;
      z_[uk] = s;
      z_[uk + 1] = std::numeric_limits<double>::infinity();
    }
    k = 0;
    const double cell2 = cell_m_ * cell_m_;
    for (int q = 0; q < n; ++q) {
      while (z_[static_cast<std::size_t>(k) + 1] < q) ++k;
      const auto uk = static_cast<std::size_t>(k);
      const double dq = q - v_[uk];
      const double d = dq * dq + f_[uk];
      g[q] = static_cast<float>(d);  // the row's input is in f_ now: overwrite in place
      const double m2 = d * cell2;
      out[q] = static_cast<float>(m2 < margin_m2_ ? m2 : margin_m2_);
    }
  }
}

}  // namespace eyecontact
