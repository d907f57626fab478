#pragma once
// BTM (paper §4.2): scans → up to two tracked bodies. EllipseBodyTracker owns the
// scan conversion, each track's beam window, one particle filter per person and the track manager
// (clustering of unexplained points, birth after N scans, death after M misses, stable ids,
// target selection). Deterministic: one Xoshiro256 seeded from the params, no clock reads
// (dt comes from the scan stamps), no threads. All buffers are sized in the constructor.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "eyecontact/tracking/body_filter.hpp"
#include "eyecontact/tracking/body_tracker.hpp"
#include "eyecontact/tracking/body_tracker_params.hpp"
#include "eyecontact/tracking/beam_model.hpp"
#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact {

// Per-track diagnostics of the last update (ESS per step etc.).
struct TrackStatus {
  std::uint32_t id = 0;
  BodyFilterStep step;
  int misses = 0;
  int age_scans = 0;
};

class EllipseBodyTracker final : public BodyTracker {
 public:
  explicit EllipseBodyTracker(const BodyTrackerParams& params);

  // Fills `out` with the live tracks, the target first (bodies[0]); pose.yaw_rad = θ, the body's
  // facing direction in the room frame.
  void update(const LaserScan& scan, BodySet& out) override;

  // The head's yaw in the room frame, from HDTM (only when the face is seen, |yaw rel. camera| <
  // 90°). Resolves the ellipse's front/back ambiguity of the target track at the next update.
  void set_heading_hint(double yaw_rad, double confidence) override;
  // Follow this id as the target; 0 (or an id that died) = the body nearest to the laser.
  void set_target(std::uint32_t id) { wanted_target_ = id; }
  std::uint32_t target_id() const { return target_; }

  // Diagnostics of the last update, one per live track.
  const std::vector<TrackStatus>& status() const { return status_; }
  const ScanPoints& points() const { return points_; }
  const BeamWindow& window(std::size_t slot) const { return windows_[slot]; }
  const BodyTrackerParams& params() const { return p_; }

 private:
  struct Track {
    bool alive = false;
    std::uint32_t id = 0;
    int misses = 0;
    int age = 0;
    int close_scans = 0;  // scans spent within merge distance of an older track
    int occluded_scans = 0;
    bool confirmed = false;  // reported only after its contour fitted once (α ≥ miss_alpha)
    double confidence = 0.0;
    BodyFilterStep last;
  };
  struct Candidate {
    bool alive = false;
    Eigen::Vector2d centre_m{0.0, 0.0};
    int hits = 0;
    bool seen = false;
  };
  struct Cluster {
    Eigen::Vector2d centre_m{0.0, 0.0};
  };
  static constexpr std::size_t kMaxCandidates = 8;
  static constexpr std::size_t kMaxClusters = 64;

  void update_tracks(double dt_s);
  void find_clusters();
  void update_candidates();
  void select_target();
  void fill(BodySet& out) const;

  BodyTrackerParams p_;
  LaserGeometry laser_;
  ScanPoints points_;
  std::vector<BeamWindow> windows_;  // one per track slot
  Xoshiro256 rng_;
  std::vector<BodyParticleFilter> filters_;
  std::vector<Track> tracks_;
  std::array<Candidate, kMaxCandidates> candidates_{};
  std::array<Cluster, kMaxClusters> clusters_{};
  std::size_t cluster_count_ = 0;
  std::vector<TrackStatus> status_;
  std::vector<Eigen::Vector2d> centres_, others_;  // scratch, sized max_tracks
  std::uint32_t next_id_ = 1;
  std::uint32_t wanted_target_ = 0;
  std::uint32_t target_ = 0;
  std::optional<double> hint_yaw_rad_;
  std::optional<Nanos> last_stamp_;
};

}  // namespace eyecontact
