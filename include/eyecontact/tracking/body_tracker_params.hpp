#pragma once
// Parameters of the BTM (paper §4.2 "Body Tracing Module"). Those the config sets (body.*,
// frames.laser, sim.seed; the `body` section of config/eyecontact.yaml) take their defaults from
// core/config.hpp; the rest are the tracker's own constants. Lengths in metres, angles in
// radians, times in seconds; degrees appear only where config meets people.

#include <cstdint>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/geometry.hpp"

namespace eyecontact {

struct BodyTrackerParams {
  // --- laser ------------------------------------------------------------------------------
  Pose2 laser_pose = FramesConfig{}.laser;  // the laser in the room frame (frames.laser)
  int laser_steps_per_rev = 1024;   // URG-04LX ARES (docs/protocols.md A8); driver reads PP
  int laser_front_step = 384;       // URG-04LX AFRT (A8)
  double laser_min_range_m = 0.020;  // DMIN: smaller values are error codes (A8)
  double laser_max_range_m = 5.6;    // DMAX (A6)
  double tracking_distance_m = BodyConfig{}.tracking_distance_m;  // Table 1: up to 3 m

  // --- body model (paper §4.2: the body is an ellipse seen at shoulder height) ----------------
  double shoulder_semi_axis_m = BodyConfig{}.shoulder_semi_axis_m;  // a: half shoulder width
  double depth_semi_axis_m = BodyConfig{}.depth_semi_axis_m;  // b: half chest depth, along θ
  int evaluation_points = 36;          // points on the contour for α; the visible ones count
  // σ_d of α = exp(−d_max²/σ_d) (paper §4.2), in m². (3 cm)² keeps α ≈ 0.4 for the URG's ~1 cm
  // noise plus the 1 cm distance-image cell, and still separates a fit from a 5 cm miss.
  double sigma_d_m2 = BodyConfig{}.sigma_d_m * BodyConfig{}.sigma_d_m;
  // Not in the paper: an evaluation point whose ray returns this much nearer, from a point that
  // belongs to another track, is occluded by that person and skipped: a body walking behind
  // another one keeps its track. With fewer than 3 usable points d_max is at least
  // occluded_point_distance_m, so hiding behind someone never scores better than a fair fit.
  double occlusion_tolerance_m = 0.10;
  double occluded_point_distance_m = 0.06;
  // Refinement of the paper's sign test: points seen at grazing incidence (cos < this between the
  // normal and the ray) are skipped too. Laser rays are sparse there (at 80° incidence the scan
  // points are ~10 cm apart along the contour at 2 m), so d_max would measure the sampling, not
  // the fit.
  double min_incidence_cos = 0.25;

  // The paper's α of the estimate (the track's confidence, its misses): nearest scan point
  // distances saturate here, so a lost track still reads a finite d_max.
  double alpha_saturation_m = 0.40;

  // --- beam model (beam_model.hpp, docs/tracking.md; not in the paper) ------------------------
  // The particles' weights: every ray across the body's bearing ± (a + margin), both ways (range
  // error of the rays that hit the body, how far the body's rays pass outside the ellipse, the
  // chord of rays that looked through it).
  double beam_window_margin_m = 0.10;
  // At most this many rays per track (every stride-th step across the window; ≤ 64, the window's
  // capacity): the cost of a particle is proportional to it.
  int beam_max_rays = 32;
  // σ of one ray's range error (URG-04LX: ±1 cm to 1 m, 1 % beyond, A6) and how many of the
  // window's rays count as independent: neighbouring rays share the body's unmodelled shape
  // (clothes, arms), so the likelihood is tempered to this many rays' worth of evidence.
  double beam_sigma_m = 0.012;
  double beam_independent_rays = 8.0;
  double beam_clip_m = 0.06;          // one ray's term saturates here (an arm, a bag)
  double beam_negative_weight = 1.0;  // weight of a ray that looked through the ellipse
  // A track is dropped beyond tracking_distance_m + this (it walked out of the tracked range).
  double leave_margin_m = 0.40;

  // --- particle filter ---------------------------------------------------------------------
  // The most particles per person (body.particles). How many are in use adapts (KLD-sampling,
  // Fox 2003): at each resampling, the number that bounds the KL distance between the particles
  // and the posterior by kld_epsilon with probability 1 − δ (kld_z its upper quantile), over
  // bins of kld_bin_m × kld_bin_m × kld_bin_rad, never fewer than min_particles. A still person
  // needs a few bins, so few particles; a turn or a birth spreads the cloud and gets up to all.
  int particles = BodyConfig{}.particles;
  int min_particles = 100;
  double kld_epsilon = 0.04;
  double kld_z = 2.326;  // δ = 0.01
  double kld_bin_m = 0.08;
  double kld_bin_rad = deg_to_rad(10.0);
  double resample_ess_fraction = 0.5;   // systematic resampling when ESS < fraction·N
  double velocity_damping_tau_s = 3.0;  // a seated / slowly walking person: v decays to 0
  double accel_noise_m_s2 = 1.5;        // random acceleration (walking starts/stops)
  double angular_accel_noise_rad_s2 = deg_to_rad(120.0);
  double max_turn_rate_rad_s = BodyConfig{}.max_turn_rate_rad_s;  // bounded: no 180° jumps
  double position_noise_m = 0.01;       // per step, on top of the velocity model
  double angle_noise_rad = deg_to_rad(1.0);
  double default_dt_s = 0.1;            // URG-04LX: 10 scans/s (A6) when stamps are missing
  double max_dt_s = 0.5;
  double birth_position_spread_m = 0.08;

  // --- track management ---------------------------------------------------------------------
  int max_tracks = BodyConfig{}.max_tracks;  // paper Table 1: two people
  double cluster_gap_m = 0.15;  // neighbours closer than this: one object (1 % noise at grazing incidence)
  int cluster_min_points = 4;
  double cluster_min_width_m = 0.08;   // a person's visible shoulder arc is 0.1..0.5 m wide
  double cluster_max_width_m = 0.70;   // wider: a wall or furniture
  // A person is a foreground object: at both ends of the cluster the scan must jump away (no
  // return, or one this much farther). Rejects fragments of walls seen at grazing incidence.
  double cluster_edge_jump_m = 0.20;
  double explained_margin_m = 0.15;    // points within a + margin of a track belong to it
  double candidate_match_m = 0.30;
  int birth_scans = BodyConfig{}.birth_scans;  // consistent scans before a track is born
  int death_misses = BodyConfig{}.death_misses;  // 1 s at 10 Hz without a fitting contour
  double miss_alpha = 0.02;            // α of the estimate below which a scan is a miss
  double min_separation_m = 0.30;      // two bodies cannot overlap: exclusion between tracks
  double separation_sigma_m = 0.05;
  double merge_distance_m = 0.15;      // two tracks this close for merge_scans: drop the younger
  int merge_scans = 5;

  // --- orientation (the ellipse cannot tell front from back) -----------------------------------
  double hint_min_confidence = 0.5;    // head-yaw hints below this are ignored
  // A walking person faces where they go (not in the paper): the heading of the track's velocity
  // is evidence for θ, a von Mises term of width heading_sigma_rad weighted by v²/(v² + v0²),
  // v0 = heading_speed_m_s, so it vanishes for a person standing or seated. Walking faster than
  // heading_flip_speed_m_s for heading_flip_scans scans with the back ahead flips the cloud by π
  // (front from back by motion).
  double heading_speed_m_s = 0.30;
  double heading_sigma_rad = deg_to_rad(12.0);
  double heading_flip_speed_m_s = 0.35;
  int heading_flip_scans = 3;

  std::uint64_t seed = SimConfig{}.seed;  // sim.seed: same seed, same tracks

  // The one mapping from the config (frames.laser, body.*, sim.seed); the daemon and
  // `eyecontact track` both build their tracker with it.
  static BodyTrackerParams from_config(const Config& c);
  bool operator==(const BodyTrackerParams&) const = default;
};

}  // namespace eyecontact
