#pragma once
// BTM step 1: a URG-04LX scan turned into points in the room frame (paper §4.2: "the distance data
// ... mapped on the 2D image plane"). Fixed capacity, no allocation.

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "eyecontact/core/observations.hpp"
#include "eyecontact/tracking/body_tracker_params.hpp"

namespace eyecontact {

// Where the laser is and how its steps map to angles. The room-frame direction of every step's
// ray is a table made once here, so that turning a scan into points, and the beam model, need no
// sin/cos per scan.
class LaserGeometry {
 public:
  explicit LaserGeometry(const Pose2& pose = {}, int steps_per_rev = 1024, int front_step = 384,
                         double min_range_m = 0.020, double max_range_m = 5.6);
  static LaserGeometry from(const BodyTrackerParams& p);

  const Pose2& pose() const { return pose_; }
  int steps_per_rev() const { return steps_per_rev_; }  // ARES (A8)
  int front_step() const { return front_step_; }        // AFRT (A8)
  double min_range_m() const { return min_range_m_; }
  double max_range_m() const { return max_range_m_; }

  double step_to_rad(int step) const;  // sensor frame, CCW from straight ahead
  double rad_per_step() const;
  // The step whose ray passes nearest to room point p (may be outside the scanned range).
  int step_of(const Eigen::Vector2d& p_room) const;
  // Unit direction of step s's ray in the room frame, s in 0..LaserScan::kMaxSteps − 1.
  double dir_x(int s) const { return dir_x_[static_cast<std::size_t>(s)]; }
  double dir_y(int s) const { return dir_y_[static_cast<std::size_t>(s)]; }

 private:
  Pose2 pose_;
  int steps_per_rev_, front_step_;
  double min_range_m_, max_range_m_;
  std::array<double, LaserScan::kMaxSteps> dir_x_{}, dir_y_{};
};

struct ScanPoints {
  // Points within the tracking distance, in step order (clustering relies on that order).
  std::array<Eigen::Vector2d, LaserScan::kMaxSteps> room_m{};
  std::array<std::uint16_t, LaserScan::kMaxSteps> step{};
  std::size_t count = 0;
  // What each step saw, for the occlusion tests and the beam model: every valid return up to the
  // laser's max range; kNothingM where it saw nothing within its range (the URG-04LX's code 0,
  // "object possibly at 22 m", A8, or a value beyond DMAX); 0 for the other error codes (no
  // answer: low intensity, strong reflection, …) and steps not scanned.
  static constexpr float kNothingM = 22.0F;
  std::array<float, LaserScan::kMaxSteps> range_by_step_m{};
  // Index into room_m of each step's point, −1 when the step has none.
  std::array<std::int16_t, LaserScan::kMaxSteps> index_by_step{};
  int first_step = 0;
  int last_step = -1;  // inclusive; last_step < first_step means an empty scan
  std::size_t dropped_error_codes = 0;
  std::size_t dropped_far = 0;  // beyond the max range or the tracking distance

  // The scanned sector in the room frame (steps first_step..last_step, each ± half a step), for
  // a cheap "is this point in view" test without atan2.
  Eigen::Vector2d origin_m{0.0, 0.0};
  Eigen::Vector2d sector_lo_dir{1.0, 0.0}, sector_hi_dir{1.0, 0.0};
  bool sector_reflex = false;  // wider than 180° (the URG-04LX's 240°)

  bool in_sector(double x_m, double y_m) const {
    if (last_step < first_step) return false;
    const double rx = x_m - origin_m.x(), ry = y_m - origin_m.y();
    const double lo = sector_lo_dir.x() * ry - sector_lo_dir.y() * rx;  // cross(lo, r)
    const double hi = rx * sector_hi_dir.y() - ry * sector_hi_dir.x();  // cross(r, hi)
    // Within 180°: both sides must agree; wider: outside only in the blind wedge behind.
    return sector_reflex ? (lo >= 0.0 || hi >= 0.0) : (lo >= 0.0 && hi >= 0.0);
  }

  double range_at(int s) const {
    return s < first_step || s > last_step ? -1.0
                                                 : static_cast<double>(range_by_step_m[s]);
  }
};

// Drops error codes (< DMIN), returns beyond DMAX and beyond the tracking distance.
void scan_to_points(const LaserScan& scan, const LaserGeometry& laser, double tracking_distance_m,
                    ScanPoints& out);

}  // namespace eyecontact
