#pragma once
// BTM step 2: the distance image of a scan (paper §4.2: the likelihood uses "the nearest distance
// data" of each evaluation point). The scan points are rasterised on a grid and
// cv::distanceTransform gives every cell its distance to the nearest point, so the particle
// filter's thousands of nearest-point queries per scan are array lookups.
//
// Buffers are allocated once (sized for the whole tracking field); each scan works on the ROI
// that bounds its points plus a margin. (cv::distanceTransform itself allocates a scratch row
// buffer internally; that is OpenCV's, not ours.)

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact {

class DistanceImage {
 public:
  // cell_m: grid resolution; field_radius_m: no point is farther than this from the laser;
  // margin_m: border around the points and the saturation value of lookups.
  DistanceImage(double cell_m, double field_radius_m, double margin_m);

  void build(const ScanPoints& points);

  // Distance (m) from p to the nearest scan point, saturated at margin_m (also outside the ROI or
  // when the scan has no points).
  double lookup(const Eigen::Vector2d& p_room) const {
    const double fx = (p_room.x() - origin_x_m_) * inv_cell_;
    const double fy = (p_room.y() - origin_y_m_) * inv_cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return margin_m_;
    const float d = dist_.ptr<float>(static_cast<int>(fy))[static_cast<int>(fx)];
    const double d_m = static_cast<double>(d) * cell_m_;
    return d_m < margin_m_ ? d_m : margin_m_;
  }

  int width_cells() const { return width_; }
  int height_cells() const { return height_; }

 private:
  double cell_m_, inv_cell_, margin_m_;
  int max_cells_;
  cv::Mat src_full_, dist_full_;  // preallocated max_cells × max_cells
  cv::Mat src_, dist_;            // views (ROI) of the current scan
  double origin_x_m_ = 0.0, origin_y_m_ = 0.0;
  int width_ = 0, height_ = 0;
};

}  // namespace eyecontact
