#include "eyecontact/tracking/ellipse_body_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace eyecontact {

namespace {
// A track that has shown no observable contour for this many times the miss limit (left the
// sector, or hidden behind someone the whole time) is dropped.
constexpr int kOccludedLifeFactor = 3;
// How many steps without a return the foreground test of a cluster looks past.
constexpr int kEdgeLookSteps = 4;
}  // namespace

EllipseBodyTracker::EllipseBodyTracker(const BodyTrackerParams& params)
    : p_(params),
      laser_(LaserGeometry::from(params)),
      rng_(params.seed) {
  const auto n = static_cast<std::size_t>(std::max(1, p_.max_tracks));
  filters_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) filters_.emplace_back(p_);
  windows_.resize(n);
  tracks_.resize(n);
  status_.reserve(n);
  centres_.resize(n);
  others_.resize(n);
}

void EllipseBodyTracker::set_heading_hint(double yaw_rad, double confidence) {
  if (confidence >= p_.hint_min_confidence) {
    hint_yaw_rad_ = yaw_rad;
  } else {
    hint_yaw_rad_.reset();
  }
}

void EllipseBodyTracker::update(const LaserScan& scan, BodySet& out) {
  // dt from the scans' own stamps (no clock reads): lockstep simulation and replay see the same.
  double dt_s = p_.default_dt_s;
  if (last_stamp_ && scan.stamp > *last_stamp_) {
    dt_s = std::min(p_.max_dt_s, to_seconds(scan.stamp - *last_stamp_));
  }
  last_stamp_ = scan.stamp;

  scan_to_points(scan, laser_, p_.tracking_distance_m, points_);
  update_tracks(dt_s);
  find_clusters();
  update_candidates();
  select_target();
  hint_yaw_rad_.reset();  // a hint is for the scan it came with
  fill(out);
  out.stamp = scan.stamp;
}

void EllipseBodyTracker::update_tracks(double dt_s) {
  const std::size_t n = tracks_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const BodyState& e = filters_[i].estimate();
    centres_[i] = {e.x_m, e.y_m};
  }
  status_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    Track& t = tracks_[i];
    if (!t.alive) continue;
    int others = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && tracks_[j].alive) others_[static_cast<std::size_t>(others++)] = centres_[j];
    }
    // The rays across where the body will be after this step.
    const BodyState& e = filters_[i].estimate();
    build_beam_window(laser_, points_, {e.x_m + e.vx_m_s * dt_s, e.y_m + e.vy_m_s * dt_s},
                      others_.data(), others, p_, windows_[i]);
    t.last = filters_[i].update(dt_s, laser_, points_, windows_[i], others_.data(), others, rng_);
    if (hint_yaw_rad_ && t.id == target_) filters_[i].apply_heading_hint(*hint_yaw_rad_);
    ++t.age;
    if (t.last.occluded) {
      ++t.occluded_scans;
      t.confidence *= 0.9;  // coasting on the motion model: trust fades
    } else {
      t.occluded_scans = 0;
      t.confidence = t.last.alpha;
      t.misses = t.last.alpha < p_.miss_alpha ? t.misses + 1 : 0;
      if (t.misses == 0) t.confirmed = true;
    }
  }
  // Two tracks on one person (e.g. a birth from a stray cluster beside a track): drop the younger.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || !tracks_[i].alive || !tracks_[j].alive || tracks_[j].id < tracks_[i].id) {
        continue;
      }
      const BodyState& a = filters_[i].estimate();
      const BodyState& b = filters_[j].estimate();
      if (std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) < p_.merge_distance_m) {
        if (++tracks_[j].close_scans >= p_.merge_scans) tracks_[j].alive = false;
      } else {
        tracks_[j].close_scans = 0;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    Track& t = tracks_[i];
    if (!t.alive) continue;
    const BodyState& e = filters_[i].estimate();
    const double r = std::hypot(e.x_m - laser_.pose().x_m, e.y_m - laser_.pose().y_m);
    if (t.misses >= p_.death_misses || t.occluded_scans >= kOccludedLifeFactor * p_.death_misses ||
        r > p_.tracking_distance_m + p_.leave_margin_m) {
      t.alive = false;
    }
    if (t.alive) status_.push_back(TrackStatus{t.id, t.last, t.misses, t.age});
  }
}

void EllipseBodyTracker::find_clusters() {
  // Scan points not explained by a live track, grouped in step order: neighbours closer than
  // cluster_gap_m are one object. Objects of a person's size are birth candidates; walls and
  // large furniture are too wide.
  cluster_count_ = 0;
  const double explained_r = p_.shoulder_semi_axis_m + p_.explained_margin_m;
  const double explained_r2 = explained_r * explained_r;
  const std::size_t n_tracks = tracks_.size();
  std::size_t begin = 0;
  std::size_t count = 0;
  Eigen::Vector2d sum{0.0, 0.0}, lo{0.0, 0.0}, hi{0.0, 0.0};
  // True when the scan jumps away behind step `edge` (whose range is r_m) towards `outside`.
  // Steps without a return (error codes) are looked past, a few of them: a dropped value beside
  // a wall fragment must not make it look free-standing.
  auto edge_is_free = [&](int edge, int dir) {
    const double r_edge = points_.range_at(edge);
    for (int k = 1; k <= kEdgeLookSteps; ++k) {
      const double r_out = points_.range_at(edge + dir * k);
      if (r_out < 0.0) return true;  // the end of the scanned sector
      if (r_out > 0.0) return r_out > r_edge + p_.cluster_edge_jump_m;
    }
    return true;  // no return at all beside it: free space (or beyond DMAX)
  };
  auto close_cluster = [&] {
    if (count >= static_cast<std::size_t>(p_.cluster_min_points) &&
        cluster_count_ < kMaxClusters) {
      const double width = (hi - lo).norm();
      const int s0 = points_.step[begin];
      const int s1 = points_.step[begin + count - 1];
      if (width >= p_.cluster_min_width_m && width <= p_.cluster_max_width_m &&
          edge_is_free(s0, -1) && edge_is_free(s1, +1)) {
        const Eigen::Vector2d centroid = sum / static_cast<double>(count);
        // The laser sees the near side; the body's centre is about one depth semi-axis behind.
        Eigen::Vector2d ray = centroid - laser_.pose().position();
        const double len = ray.norm();
        if (len > 1e-6) ray /= len;
        clusters_[cluster_count_++].centre_m = centroid + p_.depth_semi_axis_m * ray;
      }
    }
    count = 0;
  };
  for (std::size_t k = 0; k < points_.count; ++k) {
    const Eigen::Vector2d& q = points_.room_m[k];
    bool explained = false;
    for (std::size_t i = 0; i < n_tracks && !explained; ++i) {
      if (!tracks_[i].alive) continue;
      const BodyState& e = filters_[i].estimate();
      const double dx = q.x() - e.x_m, dy = q.y() - e.y_m;
      explained = dx * dx + dy * dy < explained_r2;
    }
    if (explained) {
      close_cluster();
      continue;
    }
    if (count > 0 && (q - points_.room_m[k - 1]).norm() > p_.cluster_gap_m) close_cluster();
    if (count == 0) {
      begin = k;
      sum.setZero();
      lo = hi = q;
    }
    sum += q;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    ++count;
  }
  close_cluster();
}

void EllipseBodyTracker::update_candidates() {
  for (Candidate& c : candidates_) c.seen = false;
  for (std::size_t k = 0; k < cluster_count_; ++k) {
    const Eigen::Vector2d& q = clusters_[k].centre_m;
    Candidate* best = nullptr;
    double best_d = p_.candidate_match_m;
    for (Candidate& c : candidates_) {
      if (!c.alive || c.seen) continue;
      const double d = (c.centre_m - q).norm();
      if (d < best_d) {
        best_d = d;
        best = &c;
      }
    }
    if (best == nullptr) {
      for (Candidate& c : candidates_) {
        if (!c.alive) {
          c = Candidate{true, q, 0, false};
          best = &c;
          break;
        }
      }
    }
    if (best == nullptr) continue;  // more unexplained objects than slots: try next scan
    best->centre_m = q;
    ++best->hits;
    best->seen = true;
  }
  for (Candidate& c : candidates_) {
    if (c.alive && !c.seen) c.alive = false;  // "consistent scans" means consecutive ones
    if (!c.alive || c.hits < p_.birth_scans) continue;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (tracks_[i].alive) continue;
      tracks_[i] = Track{};
      tracks_[i].alive = true;
      tracks_[i].id = next_id_++;
      filters_[i].init(c.centre_m.x(), c.centre_m.y(), laser_.pose().position(), rng_);
      c.alive = false;
      break;
    }
  }
}

void EllipseBodyTracker::select_target() {
  target_ = 0;
  double best_r = 0.0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!tracks_[i].alive || !tracks_[i].confirmed) continue;
    if (wanted_target_ != 0 && tracks_[i].id == wanted_target_) {
      target_ = wanted_target_;
      return;
    }
    const BodyState& e = filters_[i].estimate();
    const double r = std::hypot(e.x_m - laser_.pose().x_m, e.y_m - laser_.pose().y_m);
    if (target_ == 0 || r < best_r) {
      target_ = tracks_[i].id;
      best_r = r;
    }
  }
  // The wanted id is not (or no longer) alive: the nearest one stands in.
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].alive && tracks_[i].confirmed && tracks_[i].id == wanted_target_) {
      target_ = wanted_target_;
    }
  }
}

void EllipseBodyTracker::fill(BodySet& out) const {
  out.count = 0;
  auto add = [&](std::size_t i) {
    if (out.count >= BodySet::kMaxBodies) return;
    const BodyState& e = filters_[i].estimate();
    BodyEstimate& b = out.bodies[out.count++];
    b.id = tracks_[i].id;
    b.pose = Pose2{e.x_m, e.y_m, wrap_angle(e.theta_rad)};
    b.distance_m = std::hypot(e.x_m - laser_.pose().x_m, e.y_m - laser_.pose().y_m);
    b.confidence = std::clamp(tracks_[i].confidence, 0.0, 1.0);
  };
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].alive && tracks_[i].confirmed && tracks_[i].id == target_) add(i);
  }
  // The others in id order (stable for consumers).
  std::uint32_t last = 0;
  for (std::size_t round = 0; round < tracks_.size(); ++round) {
    std::size_t pick = tracks_.size();
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      const Track& t = tracks_[i];
      if (!t.alive || !t.confirmed || t.id == target_ || t.id <= last) continue;
      if (pick == tracks_.size() || t.id < tracks_[pick].id) pick = i;
    }
    if (pick == tracks_.size()) break;
    last = tracks_[pick].id;
    add(pick);
  }
}

BodyTrackerParams BodyTrackerParams::from_config(const Config& c) {
  BodyTrackerParams p;
  p.laser_pose = c.frames.laser;
  p.tracking_distance_m = c.body.tracking_distance_m;
  p.shoulder_semi_axis_m = c.body.shoulder_semi_axis_m;
  p.depth_semi_axis_m = c.body.depth_semi_axis_m;
  p.sigma_d_m2 = c.body.sigma_d_m * c.body.sigma_d_m;
  p.particles = c.body.particles;
  p.max_tracks = c.body.max_tracks;
  p.birth_scans = c.body.birth_scans;
  p.death_misses = c.body.death_misses;
  p.max_turn_rate_rad_s = c.body.max_turn_rate_rad_s;
  p.seed = c.sim.seed;
  return p;
}

}  // namespace eyecontact
