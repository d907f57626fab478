#pragma once
// BTM step 2: the distance image of a scan (paper §4.2: the likelihood uses "the nearest distance
// data" of each evaluation point). The scan points near one track are rasterised on a grid and an
// exact Euclidean distance transform gives every cell its squared distance to the nearest point,
// so the particle filter's thousands of nearest-point queries per scan are array lookups.
//
// One image per track, a square of ±half_size_m around the track's predicted centre: the
// particles' contours never reach farther, and a small grid is cheap to transform (120 × 120
// cells at the defaults). The transform is our own two-pass exact EDT (a column sweep, then the
// lower envelope of parabolas per row, Felzenszwalb & Huttenlocher 2012) on buffers allocated in
// the constructor: build() and lookup() never allocate. It agrees with OpenCV's
// cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE) cell for cell (tests/unit/tracking).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact {

class DistanceImage {
 public:
  // cell_m: grid resolution; half_size_m: the image spans centre ± half_size_m; margin_m: lookups
  // saturate at this distance (also outside the image, or when no point falls inside it).
  DistanceImage(double cell_m, double half_size_m, double margin_m);

  // Rasterises the points within the square around centre_m and transforms.
  void build(const ScanPoints& points, const Eigen::Vector2d& centre_m);

  // Squared distance (m²) from (x, y) to the nearest scan point, saturated at margin_m².
  double lookup_squared(double x_m, double y_m) const {
    const double fx = (x_m - origin_x_m_) * inv_cell_;
    const double fy = (y_m - origin_y_m_) * inv_cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < size_ && fy < size_)) return margin_m2_;
    return d2_m2_[static_cast<std::size_t>(static_cast<int>(fy) * size_ + static_cast<int>(fx))];
  }
  // Distance (m), saturated at margin_m.
  double lookup(const Eigen::Vector2d& p_room) const;
  double margin_m() const { return margin_m_; }

  int size_cells() const { return size_; }
  int points_inside() const { return points_inside_; }
  // Squared distance in cells² of cell (col, row), before saturation (tests compare with OpenCV).
  float cell_d2(int col, int row) const {
    return cell_d2_[static_cast<std::size_t>(row * size_ + col)];
  }

 private:
  void transform();

  double cell_m_, inv_cell_, margin_m_, margin_m2_;
  int size_;  // cells per side
  double origin_x_m_ = 0.0, origin_y_m_ = 0.0;
  int points_inside_ = 0;
  std::vector<std::uint8_t> seed_;   // 1 where a scan point falls
  std::vector<float> cell_d2_;       // cells², exact EDT
  std::vector<float> d2_m2_;         // m², saturated: what lookups read
  // scratch of the two passes
  std::vector<double> f_, z_;  // envelope: value at its parabola's column, boundaries
  std::vector<int> v_;         // envelope: columns of its parabolas
  std::vector<int> cols_;      // columns holding a seed, ascending
  std::vector<int> last_;      // per column: row of the last seed seen by the sweep
};

}  // namespace eyecontact
