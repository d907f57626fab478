#pragma once
// PtuDriver: the host side of a PTU-D46 on a serial line (docs/protocols.md Part B), implementing the
// PanTiltUnit interface the daemon's ptu-driver thread calls. The bytes go through a
// serial::Link (a real port, or a pty in tests), the protocol through the sans-IO host codec
// (host_codec.hpp); this class owns only the dialogue policy: bring-up, transactions with
// timeouts, resync, feedback polling, host-side limits, reconnection.
//
// Threading: one thread (the ptu-driver thread) calls every method; the class does no locking.
// Blocking: command() waits for the unit's replies (bounded by Options::reply_timeout per reply);
// poll() returns within its timeout plus at most one reconnect attempt (a few reply timeouts).
// Device trouble never throws: it is counted in Stats, logged on the "ptu" logger and answered by
// resync or reconnection. Only programmer mistakes (a null link) throw, at construction.
//
// Host-side safety (the PTU is never commanded outside its limits): every
// position target is clamped to the PN/PX/TN/TX the unit reported and every speed to its PL/PU,
// TL/TU, before any byte is written. Nothing here is hard-coded from the manual's example unit.

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/devices/device_health.hpp"
#include "eyecontact/devices/pan_tilt.hpp"
#include "eyecontact/devices/ptu/conversions.hpp"
#include "eyecontact/devices/ptu/host_codec.hpp"
#include "eyecontact/devices/ptu/protocol.hpp"
#include "eyecontact/devices/ptu/reach.hpp"
#include "eyecontact/devices/serial/link.hpp"

namespace eyecontact::ptu {

struct PtuDriverOptions {
  // Per reply. At 9600 baud a 10-byte reply takes ~10 ms (B1); FLIR uses 200 ms read timeouts (B8).
  std::chrono::milliseconds reply_timeout{250};
  // How long start() keeps trying while the unit is still in its power-up banner/homing and gives
  // no or odd answers (B7, Part C #11). FLIR waits 30 s for a reset; 40 s leaves a margin.
  Nanos startup_timeout = std::chrono::seconds(40);
  // Pause between two bring-up attempts inside start().
  Nanos startup_retry = std::chrono::milliseconds(250);
  // `R` recalibration: FLIR home() waits up to 30 s for `!T!T!P!P*` (B7).
  Nanos reset_timeout = std::chrono::seconds(40);
  // Position feedback: the record needs >= 10 Hz while moving (the `ptu` record, docs/daemon.md), and the
  // motion meter (observations.hpp PtuMeter) wants every sample the line can carry: while the
  // head moves a poll follows the last one's answer after at most this (each poll waits for its
  // reply, so at 9600 bit/s the line itself sets the rate, ≈ 40 Hz). Idle polls only prove the
  // unit is alive. (flir_ptu #27: a period of 0 floods the line, so both are > 0 by
  // construction.)
  Nanos feedback_period_moving = std::chrono::milliseconds(10);
  Nanos feedback_period_idle = std::chrono::milliseconds(500);
  // This many reply timeouts in a row = the unit went silent: reconnect (flir_ptu #14/#20).
  int max_consecutive_timeouts = 3;
  // Reconnect backoff (doubling): no reconnect storm after an unplug (Part C #10).
  Nanos reconnect_backoff_initial = std::chrono::milliseconds(100);
  Nanos reconnect_backoff_max = std::chrono::seconds(2);
  // Bring-up values (PR, PN, …) are read twice and must agree: a dropped digit must not become
  // a limit.
  bool verify_unit_values = true;
  // PTU dialogue capture (`ptu.log` in the session folder): appended, one line per direction and line.
  std::string capture_path;
  // Set on the unit at each bring-up, both axes (PA/TA, PB/TB; config devices.ptu): 0 keeps
  // what the unit has. A value the unit refuses is logged and the unit's own is kept; the
  // figures used afterwards are always the ones read back.
  double accel_rad_s2 = 0.0;
  double base_speed_rad_s = 0.0;
  // PA is not on-the-fly (the unit recomputes its ramp tables, "several seconds", PTU-D300 manual p. 23):
  // its reply may take this long.
  Nanos settings_reply_timeout = std::chrono::seconds(5);
  // Head motions whose reach is checked against the unit at each bring-up (reach.hpp): a
  // warning for each one the unit cannot do as configured.
  std::vector<MotionCheck> motion_checks;
};

// What the unit said about itself at the last bring-up (B7 "Always query").
struct PtuUnitInfo {
  std::string firmware;  // `V`
  double pan_resolution_arcsec = 0.0;
  double tilt_resolution_arcsec = 0.0;
  PanTiltScale scale;
  std::int32_t pan_min_pos = 0, pan_max_pos = 0;    // PN / PX
  std::int32_t tilt_min_pos = 0, tilt_max_pos = 0;  // TN / TX
  std::int32_t pan_lower_speed_pos_s = 0, pan_upper_speed_pos_s = 0;    // PL / PU
  std::int32_t tilt_lower_speed_pos_s = 0, tilt_upper_speed_pos_s = 0;  // TL / TU
  std::int32_t pan_base_speed_pos_s = 0, tilt_base_speed_pos_s = 0;    // PB / TB
  std::int32_t pan_accel_pos_s2 = 0, tilt_accel_pos_s2 = 0;            // PA / TA

  AxisDynamics pan_dynamics() const {
    return {scale.pan, pan_min_pos, pan_max_pos, pan_lower_speed_pos_s, pan_upper_speed_pos_s,
            pan_base_speed_pos_s, pan_accel_pos_s2};
  }
  double pan_min_rad() const { return scale.pan.to_rad(pan_min_pos); }
  double pan_max_rad() const { return scale.pan.to_rad(pan_max_pos); }
  double tilt_min_rad() const { return scale.tilt.to_rad(tilt_min_pos); }
  double tilt_max_rad() const { return scale.tilt.to_rad(tilt_max_pos); }
};

struct PtuDriverStats {
  std::uint64_t garbage_lines = 0;    // lines not starting with `*`/`!` (Part C #13), ignored
  std::uint64_t failures = 0;         // `!` replies
  std::uint64_t timeouts = 0;         // a reply that did not come in time
  std::uint64_t mismatches = 0;       // a reply that did not fit the command (query vs set)
  std::uint64_t resyncs = 0;          // drain + re-query after a timeout or mismatch
  std::uint64_t position_clamps = 0;  // targets outside PN/PX/TN/TX, per axis
  std::uint64_t speed_clamps = 0;     // speeds outside PL/PU/TL/TU, per axis
  std::uint64_t limit_hits = 0;       // asynchronous `!P`/`!T` (B3)
  std::uint64_t implausible_samples = 0;  // feedback faster than the unit can move, dropped
  std::uint64_t link_losses = 0;      // EOF/EIO/write failure or silence
  std::uint64_t connect_attempts = 0; // bring-up attempts (start() and reconnects)
  std::uint64_t busy = 0;             // opens refused: another process owns the port
  std::uint64_t reconnects = 0;       // successful bring-ups after a link loss
  std::uint64_t commands_sent = 0;    // PtuCommands acknowledged by the unit
  std::uint64_t commands_dropped = 0; // PtuCommands given while disconnected
  std::uint64_t feedback_samples = 0;
  Nanos last_reconnect_duration{0};   // from the link loss to ready again
};

class PtuDriver final : public PanTiltUnit {
 public:
  PtuDriver(std::unique_ptr<serial::Link> link, Clock& clock, PtuDriverOptions options = {});
  ~PtuDriver() override;
  PtuDriver(const PtuDriver&) = delete;
  PtuDriver& operator=(const PtuDriver&) = delete;

  // Opens the link and brings the unit up, retrying for up to options.startup_timeout.
  // False when the unit never answered properly, or at once when another process owns the port
  // (Link::busy()); poll() keeps trying to reconnect afterwards.
  bool start();
  // Tries to bring the unit up for at most `budget` (the daemon does this before its session
  // starts, so session_start can carry what the unit reported). A unit not up by then is not a
  // fault yet: poll() goes on trying as after a failed start(), and the start-up timeout keeps
  // counting from this first attempt.
  bool bring_up(Nanos budget);
  bool connected() const { return connected_; }

  // PanTiltUnit. command() clamps to the unit's limits; dropped (and counted) while disconnected.
  void command(const PtuCommand& cmd) override;
  bool poll(PtuState& out, std::chrono::milliseconds timeout) override;

  // `R`: full recalibration (B7), then the unit's values are queried again (limits are found at
  // reset, D46-16). Not what kHome does (Part C #15).
  bool recalibrate();

  const PtuUnitInfo& unit() const { return unit_; }
  // options.motion_checks evaluated against the unit at the last bring-up (empty before).
  const std::vector<MotionReach>& reach() const { return reach_; }
  const PtuDriverStats& stats() const { return stats_; }
  const PtuState& state() const { return state_; }
  const std::string& last_error() const { return last_error_; }
  // Up while connected; down (unplugged, io_error, open_failed, busy, silent, lost_settings)
  // from a link loss or a failed bring-up to the next bring-up; garbage = non-reply lines and
  // resyncs.
  const DeviceHealth& health() const { return health_; }

 private:
  struct Request {
    Op op;
    std::optional<std::int32_t> value;  // absent = query
  };
  enum class Outcome { kOk, kTimeout, kMismatch, kLinkLost };
  struct Exchange {
    Outcome outcome = Outcome::kTimeout;
    std::vector<Reply> replies;  // one per request when kOk (kFailure replies included)
  };

  Exchange exchange(const std::vector<Request>& requests);
  Exchange exchange(const std::vector<Request>& requests, Nanos reply_timeout);
  Exchange exchange_with_retry(const std::vector<Request>& requests);
  bool write_bytes(std::string_view bytes);
  // Reads once for up to `timeout`; parsed replies go to pending_. False when the link is lost.
  bool read_some(std::chrono::milliseconds timeout);
  void handle_async(const Reply& r);  // limit hits, resets, garbage
  void resync();
  void discard_until_quiet(std::chrono::milliseconds quiet, std::chrono::milliseconds max);

  bool bring_up_once();
  // bring_up_once() until it works, the port is busy or `budget` is over; on failure the link is
  // closed and poll() reconnects from the backoff.
  bool try_bring_up(Nanos budget);
  bool query_unit(PtuUnitInfo& info);
  bool apply_motion_settings(PtuUnitInfo& info);
  void check_reach();
  void meter_sample(Nanos asked, Nanos answered);
  bool read_position(bool retry);
  void lose_link(std::string_view why, DeviceFault fault);
  void lose_link(std::string_view why) { lose_link(why, link_fault_); }
  void try_reconnect();

  void move_to(double pan_rad, double tilt_rad, double speed_rad_s, std::uint32_t seq,
               std::string_view what);
  std::int32_t clamp_position(std::int32_t pos, std::int32_t lo, std::int32_t hi,
                              std::string_view axis);
  std::int32_t clamp_speed(double speed_rad_s, const AxisScale& scale, std::int32_t lo,
                           std::int32_t hi, std::string_view axis);

  void capture(char direction, std::string_view text);
  void capture_rx(std::string_view bytes);
  void sleep_for(Nanos d);

  std::unique_ptr<serial::Link> link_;
  Clock& clock_;
  PtuDriverOptions options_;
  ReplyParser parser_;
  std::vector<Reply> pending_;  // parsed, not yet consumed replies
  std::string tx_;
  PtuUnitInfo unit_;
  std::vector<MotionReach> reach_;
  std::string reach_logged_;  // the warnings last logged (logged again only when they change)
  PtuDriverStats stats_;
  PtuState state_;
  std::string last_error_;

  bool connected_ = false;
  bool ever_connected_ = false;
  int consecutive_timeouts_ = 0;
  Nanos lost_at_{0};
  Nanos first_attempt_{0};
  Nanos next_reconnect_{0};
  Nanos backoff_{0};
  Nanos next_feedback_{0};
  Nanos last_sample_at_{0};
  Nanos last_sample_asked_at_{0};
  bool have_sample_ = false;
  std::int32_t pan_pos_ = 0, tilt_pos_ = 0;
  std::int32_t pan_target_pos_ = 0, tilt_target_pos_ = 0;
  bool target_pending_ = false;
  Nanos move_started_{0};
  // The last sample that differed from the one before (long ago at first).
  Nanos last_motion_at_{std::numeric_limits<std::int64_t>::min() / 2};
  // Motion meter: the recent samples (when asked, when answered, pan position). 32 reach back
  // well over PtuMeter::kMinSpan at the fastest poll rate.
  struct MeterSample {
    Nanos asked{0};
    Nanos answered{0};
    std::int32_t pan_pos = 0;
  };
  std::array<MeterSample, 32> meter_ring_{};
  std::size_t meter_ring_n_ = 0;    // valid entries
  std::size_t meter_ring_head_ = 0; // next write
  std::optional<std::int32_t> pan_speed_sent_, tilt_speed_sent_;
  std::vector<std::pair<char, std::int32_t>> logged_speed_clamps_;  // (axis, requested pos/s)
  bool reset_seen_ = false;
  std::uint64_t echo_lines_at_up_ = 0;

  std::FILE* capture_ = nullptr;
  std::string capture_rx_line_;
  DeviceHealth health_;
  DeviceFault link_fault_ = DeviceFault::kIoError;     // why the link was lost, for lose_link
  DeviceFault bring_up_fault_ = DeviceFault::kSilent;  // why the last bring-up failed
};

}  // namespace eyecontact::ptu
