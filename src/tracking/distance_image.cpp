#include "eyecontact/tracking/distance_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace eyecontact {

DistanceImage::DistanceImage(double cell_m, double field_radius_m, double margin_m)
    : cell_m_(cell_m),
      inv_cell_(1.0 / cell_m),
      margin_m_(margin_m),
      max_cells_(static_cast<int>(std::ceil(2.0 * (field_radius_m + margin_m) / cell_m)) + 2),
      src_full_(max_cells_, max_cells_, CV_8UC1),
      dist_full_(max_cells_, max_cells_, CV_32FC1) {}

void DistanceImage::build(const ScanPoints& points) {
  if (points.count == 0) {
    width_ = height_ = 0;  // every lookup saturates
    return;
  }
  double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
  double x_max = -x_min, y_max = -x_min;
  for (std::size_t i = 0; i < points.count; ++i) {
    x_min = std::min(x_min, points.room_m[i].x());
    x_max = std::max(x_max, points.room_m[i].x());
    y_min = std::min(y_min, points.room_m[i].y());
    y_max = std::max(y_max, points.room_m[i].y());
  }
  origin_x_m_ = x_min - margin_m_;
  origin_y_m_ = y_min - margin_m_;
  width_ = std::min(max_cells_, static_cast<int>((x_max - origin_x_m_ + margin_m_) * inv_cell_) + 1);
  height_ = std::min(max_cells_, static_cast<int>((y_max - origin_y_m_ + margin_m_) * inv_cell_) + 1);
  // ROI views of the preallocated buffers: no allocation; distanceTransform writes into dist_
  // in place because its size and type already match.
  src_ = src_full_(cv::Rect(0, 0, width_, height_));
  dist_ = dist_full_(cv::Rect(0, 0, width_, height_));
  src_.setTo(cv::Scalar(255));
  for (std::size_t i = 0; i < points.count; ++i) {
    const int cx = static_cast<int>((points.room_m[i].x() - origin_x_m_) * inv_cell_);
    const int cy = static_cast<int>((points.room_m[i].y() - origin_y_m_) * inv_cell_);
    if (cx >= 0 && cy >= 0 && cx < width_ && cy < height_) src_.ptr<std::uint8_t>(cy)[cx] = 0;
  }
  // Exact Euclidean distance (in cells) to the nearest zero cell, i.e. the nearest scan point.
  cv::distanceTransform(src_, dist_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
}

}  // namespace eyecontact
