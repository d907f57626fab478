#include "eyecontact/devices/ptu/driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/logging.hpp"

namespace eyecontact::ptu {
namespace {

using std::chrono::milliseconds;

std::shared_ptr<spdlog::logger> log() { return logging::get("ptu"); }

// After the wake-up space the unit may still be printing its banner (B7: >0.1 s to arrive);
// CB/DP47 sleep 100 ms before flushing (B8).
constexpr milliseconds kWakeQuiet{100};
constexpr milliseconds kWakeMaxDrain{1000};
// Resync: read until the line has been quiet this long (late replies), at most this long.
constexpr milliseconds kResyncQuiet{50};
constexpr milliseconds kResyncMax{500};
// A move is reported as moving from the command until the feedback shows motion, for at most
// this long (the first sample may come before the axis has left its position).
constexpr Nanos kMoveStartGrace = std::chrono::milliseconds(300);
// Away from the commanded target, the head has stopped once the feedback stood still this long
// (at PL = 31 pos/s a position lasts 32 ms).
constexpr Nanos kStillFor = std::chrono::milliseconds(100);
// Feedback plausibility: a sample may not imply more than this factor over the unit's own PU/TU,
// plus a few positions of slack (a dropped digit otherwise becomes a jump of the head).
constexpr double kPlausibleSpeedFactor = 1.5;
constexpr double kPlausibleSlackPos = 20.0;
// Bring-up values read twice must agree; give up after this many reads.
constexpr int kUnitQueryTries = 4;
// Position clamps are logged the first time and then every this many.
constexpr std::uint64_t kClampLogEvery = 100;

milliseconds to_ms(Nanos d) {
  return std::max(milliseconds{1}, std::chrono::duration_cast<milliseconds>(d));
}

bool is_query(const OpInfo& info, const std::optional<std::int32_t>& value) {
  return info.form == OpForm::kQuery || (info.form == OpForm::kQueryOrSet && !value);
}

std::optional<std::int32_t> to_i32(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return std::nullopt;
  const double r = std::round(*v);
  if (r < std::numeric_limits<std::int32_t>::min() || r > std::numeric_limits<std::int32_t>::max())
    return std::nullopt;
  return static_cast<std::int32_t>(r);
}

std::string escape(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\r') {
      out += "\\r";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (u < 0x20 || u >= 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace

PtuDriver::PtuDriver(std::unique_ptr<serial::Link> link, Clock& clock, PtuDriverOptions options)
    : link_(std::move(link)), clock_(clock), options_(std::move(options)) {
  if (!link_) throw std::invalid_argument("PtuDriver: null link");
  // Programmer mistakes only: a zero period would flood the line (flir_ptu #27).
  if (options_.feedback_period_moving <= Nanos{0} || options_.feedback_period_idle <= Nanos{0})
    throw std::invalid_argument("PtuDriver: feedback periods must be > 0");
  options_.max_consecutive_timeouts = std::max(1, options_.max_consecutive_timeouts);
  backoff_ = options_.reconnect_backoff_initial;
  if (!options_.capture_path.empty()) {
    capture_ = std::fopen(options_.capture_path.c_str(), "a");
    if (!capture_) {
      log()->warn("cannot open PTU capture {}; continuing without it", options_.capture_path);
    }
  }
}

PtuDriver::~PtuDriver() {
  if (capture_) {
    capture_rx({});
    std::fclose(capture_);
  }
  link_->close();
}

// ---- Capture ---------------------------------------------------------------------------------

void PtuDriver::capture(char direction, std::string_view text) {
  if (!capture_) return;
  const std::string line = escape(text);
  std::fprintf(capture_, "%.6f %c %s\n", to_seconds(clock_.now()), direction, line.c_str());
  std::fflush(capture_);
}

// Received bytes are captured a line at a time; an empty call (read timeout) flushes a partial
// line such as a `!P` limit hit, which has no line end of its own (B3).
void PtuDriver::capture_rx(std::string_view bytes) {
  if (!capture_) return;
  if (bytes.empty()) {
    if (!capture_rx_line_.empty()) capture('<', capture_rx_line_);
    capture_rx_line_.clear();
    return;
  }
  for (const char c : bytes) {
    if (c == '\n') {
      capture('<', capture_rx_line_);
      capture_rx_line_.clear();
    } else if (c != '\r') {
      capture_rx_line_.push_back(c);
    }
  }
}

// ---- Transport -------------------------------------------------------------------------------

void PtuDriver::sleep_for(Nanos d) { clock_.sleep_until(clock_.now() + d); }

bool PtuDriver::write_bytes(std::string_view bytes) {
  capture('>', bytes);
  if (!link_->is_open() || !link_->write(bytes, options_.reply_timeout)) {
    last_error_ = link_->error();
    link_fault_ = link_->present() ? DeviceFault::kIoError : DeviceFault::kUnplugged;
    return false;
  }
  return true;
}

bool PtuDriver::read_some(milliseconds timeout) {
  std::array<char, 512> buf{};
  const serial::ReadResult r = link_->read(buf, timeout);
  std::vector<Reply> replies;
  switch (r.status) {
    case serial::ReadStatus::kData: {
      const std::string_view bytes(buf.data(), r.n);
      capture_rx(bytes);
      parser_.feed(bytes, replies);
      break;
    }
    case serial::ReadStatus::kTimeout:
      capture_rx({});
      parser_.flush_pending(replies);  // a held `!P`/`!T` is a limit hit after all (host_codec)
      break;
    case serial::ReadStatus::kClosed:
    case serial::ReadStatus::kError:
      last_error_ = link_->error().empty() ? std::string("device closed") : link_->error();
      link_fault_ = r.status == serial::ReadStatus::kClosed || !link_->present()
                        ? DeviceFault::kUnplugged
                        : DeviceFault::kIoError;
      return false;
  }
  for (Reply& reply : replies) {
    if (reply.kind == ReplyKind::kSuccess || reply.kind == ReplyKind::kFailure) {
      pending_.push_back(std::move(reply));
    } else {
      handle_async(reply);
    }
  }
  return true;
}

void PtuDriver::handle_async(const Reply& r) {
  switch (r.kind) {
    case ReplyKind::kLimitHit:
      // B7: a soft limit was not enforced and the axis hit a stop; positions are out of
      // synchrony until a reset. We only report it: recalibrating is the operator's decision.
      ++stats_.limit_hits;
      log()->warn("PTU {} axis hit its stop (!{}); a recalibration (R) may be needed",
                  r.axes.pan ? "pan" : "tilt", r.axes.pan ? 'P' : 'T');
      break;
    case ReplyKind::kResetComplete:
      reset_seen_ = true;
      break;
    case ReplyKind::kUnsolicited:
      // Part C #13: banner lines, mode text, junk: counted and ignored.
      ++stats_.garbage_lines;
      if (connected_) health_.garbage();
      log()->debug("PTU sent a non-reply line, ignored: '{}'", escape(r.text));
      break;
    default:
      break;
  }
}

void PtuDriver::discard_until_quiet(milliseconds quiet, milliseconds max) {
  const Nanos end = clock_.now() + max;
  while (clock_.now() < end) {
    std::array<char, 512> buf{};
    const serial::ReadResult r = link_->read(buf, quiet);
    if (r.status == serial::ReadStatus::kTimeout) break;
    if (r.status != serial::ReadStatus::kData) break;  // the caller notices on its next read
    const std::string_view bytes(buf.data(), r.n);
    capture_rx(bytes);
    std::vector<Reply> replies;
    parser_.feed(bytes, replies);
    for (const Reply& reply : replies) {
      if (reply.kind != ReplyKind::kSuccess && reply.kind != ReplyKind::kFailure)
        handle_async(reply);
    }
  }
  capture_rx({});
  pending_.clear();
}

void PtuDriver::resync() {
  // Part C #13: after a timeout or a reply that does not fit, whatever is still on the line
  // belongs to an older question. Drain it, forget the partial line, ask again (the caller).
  ++stats_.resyncs;
  discard_until_quiet(kResyncQuiet, kResyncMax);
  link_->drain_input();
  parser_.reset();
  pending_.clear();
}

PtuDriver::Exchange PtuDriver::exchange(const std::vector<Request>& requests) {
  return exchange(requests, options_.reply_timeout);
}

PtuDriver::Exchange PtuDriver::exchange(const std::vector<Request>& requests, Nanos reply_timeout) {
  Exchange ex;
  if (!pending_.empty()) {
    // A reply nobody asked for: the dialogue is out of step.
    ++stats_.mismatches;
    if (connected_) health_.garbage();
    pending_.clear();
  }
  tx_.clear();
  for (const Request& q : requests) {
    if (q.value) {
      encode_command(tx_, q.op, *q.value);
    } else {
      encode_command(tx_, q.op);
    }
  }
  if (!write_bytes(tx_)) {
    ex.outcome = Outcome::kLinkLost;
    return ex;
  }
  Nanos deadline = clock_.now() + reply_timeout;
  std::size_t seen = 0;
  while (pending_.size() < requests.size()) {
    const Nanos now = clock_.now();
    if (now >= deadline) {
      ++stats_.timeouts;
      ++consecutive_timeouts_;
      ex.outcome = Outcome::kTimeout;
      return ex;
    }
    if (!read_some(to_ms(deadline - now))) {
      ex.outcome = Outcome::kLinkLost;
      return ex;
    }
    if (pending_.size() > seen) {
      seen = pending_.size();
      deadline = clock_.now() + reply_timeout;  // each reply gets its own timeout
    }
  }
  consecutive_timeouts_ = 0;
  ex.replies.assign(std::make_move_iterator(pending_.begin()),
                    std::make_move_iterator(pending_.begin() +
                                            static_cast<std::ptrdiff_t>(requests.size())));
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(requests.size()));
  ex.outcome = Outcome::kOk;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const Reply& r = ex.replies[i];
    if (r.kind == ReplyKind::kFailure) {
      ++stats_.failures;
      continue;
    }
    const OpInfo& info = op_info(requests[i].op);
    const bool query = is_query(info, requests[i].value);
    // Terse mode (B3): a query answers `* <value>`, a set or action a bare `*`. V answers text.
    const bool fits = query ? (requests[i].op == Op::kVersion ? !r.text.empty() : r.value.has_value())
                            : r.text.empty();
    if (!fits) {
      ++stats_.mismatches;
      if (connected_) health_.garbage();
      ex.outcome = Outcome::kMismatch;
    }
  }
  return ex;
}

PtuDriver::Exchange PtuDriver::exchange_with_retry(const std::vector<Request>& requests) {
  Exchange ex = exchange(requests);
  for (int attempt = 0; attempt < 1 && (ex.outcome == Outcome::kTimeout ||
                                          ex.outcome == Outcome::kMismatch);
       ++attempt) {
    resync();
    if (consecutive_timeouts_ >= options_.max_consecutive_timeouts) break;
    ex = exchange(requests);
  }
  if (ex.outcome == Outcome::kTimeout || ex.outcome == Outcome::kMismatch) resync();
  if (ex.outcome == Outcome::kLinkLost) {
    lose_link(last_error_);
  } else if (consecutive_timeouts_ >= options_.max_consecutive_timeouts) {
    lose_link(fmt::format("no reply to {} requests in a row", consecutive_timeouts_),
              DeviceFault::kSilent);
  }
  return ex;
}

// ---- Bring-up --------------------------------------------------------------------------------

bool PtuDriver::query_unit(PtuUnitInfo& info) {
  // B7: "Always query PR/TR, PN/PX/TN/TX, PU/PL at start-up" — model, gearing, step mode and
  // the last reset decide them.
  const std::vector<Request> q{{Op::kVersion, {}},        {Op::kPanResolution, {}},
                               {Op::kTiltResolution, {}}, {Op::kPanMin, {}},
                               {Op::kPanMax, {}},         {Op::kTiltMin, {}},
                               {Op::kTiltMax, {}},        {Op::kPanLowerSpeed, {}},
                               {Op::kPanUpperSpeed, {}},  {Op::kTiltLowerSpeed, {}},
                               {Op::kTiltUpperSpeed, {}}, {Op::kPanBaseSpeed, {}},
                               {Op::kTiltBaseSpeed, {}},  {Op::kPanAccel, {}},
                               {Op::kTiltAccel, {}}};
  std::optional<std::vector<double>> previous;
  for (int attempt = 0; attempt < kUnitQueryTries; ++attempt) {
    const Exchange ex = exchange(q);
    if (ex.outcome == Outcome::kLinkLost) return false;
    const bool ok = ex.outcome == Outcome::kOk &&
                    std::none_of(ex.replies.begin(), ex.replies.end(), [](const Reply& r) {
                      return r.kind == ReplyKind::kFailure;
                    });
    if (!ok) {
      resync();
      previous.reset();
      if (consecutive_timeouts_ >= options_.max_consecutive_timeouts) return false;
      continue;
    }
    std::vector<double> values;
    for (std::size_t i = 1; i < ex.replies.size(); ++i) values.push_back(*ex.replies[i].value);
    if (options_.verify_unit_values && (!previous || *previous != values)) {
      previous = values;
      continue;  // read again: both reads must agree
    }
    PtuUnitInfo u;
    u.firmware = ex.replies[0].text;
    u.pan_resolution_arcsec = values[0];
    u.tilt_resolution_arcsec = values[1];
    const auto pn = to_i32(values[2]), px = to_i32(values[3]);
    const auto tn = to_i32(values[4]), tx = to_i32(values[5]);
    const auto pl = to_i32(values[6]), pu = to_i32(values[7]);
    const auto tl = to_i32(values[8]), tu = to_i32(values[9]);
    const auto pb = to_i32(values[10]), tb = to_i32(values[11]);
    const auto pa = to_i32(values[12]), ta = to_i32(values[13]);
    const bool sane = std::isfinite(values[0]) && values[0] > 0.0 && std::isfinite(values[1]) &&
                      values[1] > 0.0 && pn && px && tn && tx && pl && pu && tl && tu &&
                      *pn < *px && *tn < *tx && *pl >= 0 && *pl <= *pu && *pu > 0 &&
                      *tl >= 0 && *tl <= *tu && *tu > 0 && pb && tb && pa && ta && *pb >= 0 &&
                      *tb >= 0 && *pa > 0 && *ta > 0;
    if (!sane) {
      log()->warn("PTU reported implausible values (PR {} TR {} PN {} PX {} TN {} TX {} PL {} PU "
                  "{} TL {} TU {} PB {} TB {} PA {} TA {}); asking again",
                  values[0], values[1], values[2], values[3], values[4], values[5], values[6],
                  values[7], values[8], values[9], values[10], values[11], values[12], values[13]);
      previous.reset();
      continue;
    }
    u.scale.pan = AxisScale::from_arcsec_per_pos(u.pan_resolution_arcsec);
    u.scale.tilt = AxisScale::from_arcsec_per_pos(u.tilt_resolution_arcsec);
    u.pan_min_pos = *pn;
    u.pan_max_pos = *px;
    u.tilt_min_pos = *tn;
    u.tilt_max_pos = *tx;
    u.pan_lower_speed_pos_s = *pl;
    u.pan_upper_speed_pos_s = *pu;
    u.tilt_lower_speed_pos_s = *tl;
    u.tilt_upper_speed_pos_s = *tu;
    u.pan_base_speed_pos_s = *pb;
    u.tilt_base_speed_pos_s = *tb;
    u.pan_accel_pos_s2 = *pa;
    u.tilt_accel_pos_s2 = *ta;
    info = std::move(u);
    return true;
  }
  return false;
}

bool PtuDriver::read_position(bool retry) {
  const std::vector<Request> q{{Op::kPanPosition, {}}, {Op::kTiltPosition, {}}};
  const Nanos asked_at = clock_.now();
  const Exchange ex = retry ? exchange_with_retry(q) : exchange(q);
  if (ex.outcome != Outcome::kOk) return false;
  const auto pan = to_i32(ex.replies[0].value);
  const auto tilt = to_i32(ex.replies[1].value);
  if (!pan || !tilt) return false;  // a `!` to a position query
  if (connected_ && (parser_.counters().echo_lines != echo_lines_at_up_ ||
                     ex.replies[0].text.find(' ') != std::string::npos ||
                     ex.replies[1].text.find(' ') != std::string::npos)) {
    // Echoed or verbose replies: the unit is back in its factory state (B3), i.e. it was power
    // cycled or reset behind our back, and its limits may have changed (D46-16). Start over.
    lose_link("the unit lost its settings (echo/verbose replies): power cycle or reset?",
              DeviceFault::kLostSettings);
    return false;
  }
  const Nanos now = clock_.now();
  if (have_sample_) {
    // The unit took each sample somewhere between our question and its answer, so the most
    // time that can lie between two samples is from the last question to this answer: a bound
    // that a late-scheduled reader cannot turn into a false alarm.
    const double dt_s = to_seconds(now - last_sample_asked_at_);
    const double max_pan = unit_.pan_upper_speed_pos_s * dt_s * kPlausibleSpeedFactor + kPlausibleSlackPos;
    const double max_tilt = unit_.tilt_upper_speed_pos_s * dt_s * kPlausibleSpeedFactor + kPlausibleSlackPos;
    if (std::abs(static_cast<double>(*pan) - pan_pos_) > max_pan ||
        std::abs(static_cast<double>(*tilt) - tilt_pos_) > max_tilt) {
      ++stats_.implausible_samples;
      log()->debug("PTU feedback {} {} implausible after {} {} ({:.3f} s); dropped", *pan, *tilt,
                   pan_pos_, tilt_pos_, dt_s);
      return false;
    }
  }
  const bool moved = have_sample_ && (*pan != pan_pos_ || *tilt != tilt_pos_);
  pan_pos_ = *pan;
  tilt_pos_ = *tilt;
  have_sample_ = true;
  last_sample_at_ = now;
  last_sample_asked_at_ = asked_at;
  if (moved) last_motion_at_ = now;
  const bool at_target = pan_pos_ == pan_target_pos_ && tilt_pos_ == tilt_target_pos_;
  if (at_target) target_pending_ = false;
  const bool starting = target_pending_ && now - move_started_ < kMoveStartGrace;
  state_.stamp = now;
  state_.connected = true;
  // At the commanded target the move is over (the profile ends there). Elsewhere (a halt, a
  // target the unit clamped) the head counts as moving until the feedback has stood still for
  // kStillFor: polled fast, two samples of a slow axis can show the same position in motion.
  state_.moving = !at_target && (moved || starting || now - last_motion_at_ < kStillFor);
  state_.pan_rad = unit_.scale.pan.to_rad(pan_pos_);
  state_.tilt_rad = unit_.scale.tilt.to_rad(tilt_pos_);
  ++stats_.feedback_samples;
  meter_sample(asked_at, now);
  return true;
}

void PtuDriver::meter_sample(Nanos asked, Nanos answered) {
  meter_ring_[meter_ring_head_] = MeterSample{asked, answered, pan_pos_};
  meter_ring_head_ = (meter_ring_head_ + 1) % meter_ring_.size();
  meter_ring_n_ = std::min(meter_ring_n_ + 1, meter_ring_.size());
  PtuMeter& m = state_.meter;
  if (m.seq == 0) return;
  ++m.samples;
  m.pan_min_rad = std::min(m.pan_min_rad, state_.pan_rad);
  m.pan_max_rad = std::max(m.pan_max_rad, state_.pan_rad);
  // The unit took each sample somewhere between our question and its answer, so two samples lie
  // at most from the older question to the newer answer apart: the speed over that time is a
  // lower bound of the true one, whatever the scheduling did (a late read, a busy emulator).
  // The newest older sample at least kMinSpan before this one by that measure.
  for (std::size_t k = 1; k < meter_ring_n_; ++k) {
    const MeterSample& old =
        meter_ring_[(meter_ring_head_ + meter_ring_.size() - 1 - k) % meter_ring_.size()];
    const Nanos span = answered - old.asked;
    if (span < PtuMeter::kMinSpan) continue;
    const double v = std::abs(unit_.scale.pan.to_rad(pan_pos_ - old.pan_pos)) / to_seconds(span);
    m.peak_speed_rad_s = std::max(m.peak_speed_rad_s, v);
    break;
  }
}

bool PtuDriver::apply_motion_settings(PtuUnitInfo& info) {
  // PA/TA, PB/TB from the config, in positions of each axis; sent only when the unit has other
  // values (PA makes the unit recompute its ramp tables). Refusals are logged, not fatal: the
  // figures read back below are what the head then moves by.
  std::vector<Request> q;
  q.reserve(4);  // (also keeps GCC 12's -Wstringop-overflow false positive away)
  const auto want = [](double rad, const AxisScale& scale) {
    return static_cast<std::int32_t>(std::clamp(std::round(scale.to_pos_exact(rad)), 0.0, 2e9));
  };
  if (options_.accel_rad_s2 > 0.0) {
    const std::int32_t pa = std::max(1, want(options_.accel_rad_s2, info.scale.pan));
    const std::int32_t ta = std::max(1, want(options_.accel_rad_s2, info.scale.tilt));
    if (pa != info.pan_accel_pos_s2) q.push_back({Op::kPanAccel, pa});
    if (ta != info.tilt_accel_pos_s2) q.push_back({Op::kTiltAccel, ta});
  }
  if (options_.base_speed_rad_s > 0.0) {
    const std::int32_t pb = want(options_.base_speed_rad_s, info.scale.pan);
    const std::int32_t tb = want(options_.base_speed_rad_s, info.scale.tilt);
    if (pb != info.pan_base_speed_pos_s) q.push_back({Op::kPanBaseSpeed, pb});
    if (tb != info.tilt_base_speed_pos_s) q.push_back({Op::kTiltBaseSpeed, tb});
  }
  if (q.empty()) return true;
  const Exchange ex = exchange(q, options_.settings_reply_timeout);
  if (ex.outcome != Outcome::kOk) {
    resync();
    return false;
  }
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (ex.replies[i].kind == ReplyKind::kFailure)
      log()->warn("PTU refused {}{} (devices.ptu): '! {}'; it keeps its own value",
                  mnemonic(q[i].op), *q[i].value, ex.replies[i].text);
  }
  // Read back what the unit now has (a refused value kept the old one).
  return query_unit(info);
}

void PtuDriver::check_reach() {
  reach_.clear();
  std::string warnings;
  const AxisDynamics pan = unit_.pan_dynamics();
  for (const MotionCheck& c : options_.motion_checks) {
    reach_.push_back(ptu::reach(pan, c));
    if (!reach_.back().reachable) warnings += describe(reach_.back(), pan) + "\n";
  }
  if (warnings == reach_logged_) return;
  reach_logged_ = warnings;
  std::string_view rest = warnings;
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    log()->warn("PTU cannot move as configured: {}", rest.substr(0, nl));
    rest.remove_prefix(nl + 1);
  }
}

bool PtuDriver::bring_up_once() {
  if (stats_.connect_attempts == 0) first_attempt_ = clock_.now();
  ++stats_.connect_attempts;
  bring_up_fault_ = DeviceFault::kOpenFailed;
  if (!link_->is_open()) {
    if (!link_->open()) {
      if (link_->busy()) {
        // Another process owns the port (a second daemon, a probe): never talk through it.
        ++stats_.busy;
        bring_up_fault_ = DeviceFault::kBusy;
        if (link_->error() != last_error_) log()->warn("PTU port {}", link_->error());
      }
      last_error_ = link_->error();
      return false;
    }
  }
  bring_up_fault_ = DeviceFault::kSilent;  // open, but no proper answer (yet)
  parser_.reset();
  pending_.clear();
  consecutive_timeouts_ = 0;
  // B8 (CB/DP47): a space wakes the unit (and stops an autoscan, B4 `M`), then flush what it
  // printed so far — the power-up banner, an `Initializing...` (B7).
  if (!write_bytes(" ")) return false;
  discard_until_quiet(kWakeQuiet, kWakeMaxDrain);
  link_->drain_input();
  parser_.reset();
  // B8: terse feedback and echo off first. Until ED takes effect the replies come echoed
  // (`ft *`, B3); the parser skips the echo. A unit still homing answers nothing (a timeout) or
  // `!` (odd answers, B7): this attempt fails and start() tries again.
  const auto ok = [&](const Exchange& ex) {
    return ex.outcome == Outcome::kOk &&
           std::none_of(ex.replies.begin(), ex.replies.end(),
                        [](const Reply& r) { return r.kind == ReplyKind::kFailure; });
  };
  Exchange ex = exchange({{Op::kTerse, {}}, {Op::kEchoDisable, {}}});
  if (!ok(ex)) {
    resync();
    return false;
  }
  // FLIR forces position control (`ci`, B6); immediate execution so each move starts at once.
  ex = exchange({{Op::kControlIndependent, {}}, {Op::kImmediate, {}}});
  if (!ok(ex)) {
    resync();
    return false;
  }
  PtuUnitInfo info;
  if (!query_unit(info)) return false;
  if (!apply_motion_settings(info)) return false;
  unit_ = std::move(info);
  check_reach();
  have_sample_ = false;
  pan_speed_sent_.reset();
  tilt_speed_sent_.reset();
  target_pending_ = false;
  if (!read_position(false)) {
    resync();
    return false;
  }
  connected_ = true;
  health_.up();
  echo_lines_at_up_ = parser_.counters().echo_lines;
  pan_target_pos_ = pan_pos_;
  tilt_target_pos_ = tilt_pos_;
  state_.connected = true;
  next_feedback_ = clock_.now() + options_.feedback_period_idle;
  log()->info("PTU up on {}: '{}'; pan {:.4f}\"/pos [{}, {}] = [{:.1f}, {:.1f}] deg, tilt "
              "{:.4f}\"/pos [{}, {}] = [{:.1f}, {:.1f}] deg; speed pan [{}, {}] tilt [{}, {}] pos/s; "
              "base pan {} tilt {} pos/s; accel pan {} tilt {} pos/s²",
              link_->describe(), unit_.firmware, unit_.pan_resolution_arcsec, unit_.pan_min_pos,
              unit_.pan_max_pos, rad_to_deg(unit_.pan_min_rad()), rad_to_deg(unit_.pan_max_rad()),
              unit_.tilt_resolution_arcsec, unit_.tilt_min_pos, unit_.tilt_max_pos,
              rad_to_deg(unit_.tilt_min_rad()), rad_to_deg(unit_.tilt_max_rad()),
              unit_.pan_lower_speed_pos_s, unit_.pan_upper_speed_pos_s,
              unit_.tilt_lower_speed_pos_s, unit_.tilt_upper_speed_pos_s,
              unit_.pan_base_speed_pos_s, unit_.tilt_base_speed_pos_s, unit_.pan_accel_pos_s2,
              unit_.tilt_accel_pos_s2);
  return true;
}

bool PtuDriver::try_bring_up(Nanos budget) {
  const Nanos t0 = clock_.now();
  const Nanos deadline = t0 + budget;
  while (true) {
    if (bring_up_once()) {
      ever_connected_ = true;
      backoff_ = options_.reconnect_backoff_initial;
      log()->info("PTU ready after {:.2f} s", to_seconds(clock_.now() - t0));
      return true;
    }
    // A busy port does not come free by waiting for the unit: give up now (the owner is named).
    if (bring_up_fault_ == DeviceFault::kBusy) break;
    if (clock_.now() + options_.startup_retry >= deadline) break;
    log()->debug("PTU not ready yet ({}); retrying", last_error_.empty() ? "no proper answer"
                                                                         : last_error_);
    sleep_for(options_.startup_retry);
  }
  link_->close();
  next_reconnect_ = clock_.now() + backoff_;
  return false;
}

bool PtuDriver::start() {
  if (try_bring_up(options_.startup_timeout)) return true;
  health_.down(bring_up_fault_);
  if (bring_up_fault_ == DeviceFault::kBusy)
    log()->error("PTU on {} is not ours ({}); will keep trying", link_->describe(), last_error_);
  else
    log()->error("PTU on {} did not come up within {:.0f} s ({}); will keep trying",
                 link_->describe(), to_seconds(options_.startup_timeout),
                 last_error_.empty() ? "no proper answer" : last_error_);
  return false;
}

bool PtuDriver::bring_up(Nanos budget) {
  if (try_bring_up(budget)) return true;
  log()->info("PTU on {} not up within {:.1f} s ({}); the session starts and the driver keeps "
              "trying",
              link_->describe(), to_seconds(budget),
              last_error_.empty() ? "no proper answer" : last_error_);
  return false;
}

void PtuDriver::lose_link(std::string_view why, DeviceFault fault) {
  link_->close();
  parser_.reset();
  pending_.clear();
  if (!connected_) return;
  health_.down(fault);
  connected_ = false;
  state_.connected = false;
  state_.moving = false;
  ++stats_.link_losses;
  lost_at_ = clock_.now();
  backoff_ = options_.reconnect_backoff_initial;
  next_reconnect_ = lost_at_ + backoff_;
  log()->warn("PTU link lost on {}: {}; reconnecting", link_->describe(), why);
}

void PtuDriver::try_reconnect() {
  if (bring_up_once()) {
    if (ever_connected_) {
      ++stats_.reconnects;
      stats_.last_reconnect_duration = clock_.now() - lost_at_;
      log()->info("PTU reconnected after {:.2f} s", to_seconds(stats_.last_reconnect_duration));
      // The unit kept its power while the line was gone and may still be moving toward the
      // last target: stop it; the loop decides where the head goes next.
      const Exchange ex = exchange({{Op::kHalt, {}}});
      if (ex.outcome == Outcome::kOk) {
        target_pending_ = false;
        pan_target_pos_ = pan_pos_;
        tilt_target_pos_ = tilt_pos_;
      } else {
        resync();
      }
    }
    ever_connected_ = true;
    backoff_ = options_.reconnect_backoff_initial;
    return;
  }
  // Close so the next attempt reopens the path (a replugged adapter is a new device).
  link_->close();
  // A fault (counted once): after a link loss, a unit that is absent, or one that has not come
  // up within the start-up timeout. A unit still homing at start-up is only coming up.
  if (ever_connected_ || bring_up_fault_ == DeviceFault::kOpenFailed ||
      bring_up_fault_ == DeviceFault::kBusy ||
      clock_.now() - first_attempt_ >= options_.startup_timeout)
    health_.down(bring_up_fault_);
  backoff_ = std::min(backoff_ * 2, options_.reconnect_backoff_max);
  next_reconnect_ = clock_.now() + backoff_;
}

// ---- PanTiltUnit -----------------------------------------------------------------------------

bool PtuDriver::poll(PtuState& out, milliseconds timeout) {
  const Nanos deadline = clock_.now() + timeout;
  bool fresh = false;
  while (!fresh) {
    const Nanos now = clock_.now();
    if (!connected_) {
      if (now >= next_reconnect_) {
        try_reconnect();
        fresh = connected_;
        continue;
      }
      if (now >= deadline) break;
      clock_.sleep_until(std::min(deadline, next_reconnect_));
      continue;
    }
    if (now >= next_feedback_) {
      const bool moving = state_.moving || target_pending_;
      const Nanos period = moving ? options_.feedback_period_moving : options_.feedback_period_idle;
      // Absolute schedule; after an overrun skip ahead instead of bursting (as the 30 Hz loop does).
      next_feedback_ += period;
      if (next_feedback_ <= now) next_feedback_ = now + period;
      fresh = read_position(true);
      if (fresh && state_.moving && !moving) {
        next_feedback_ = now + options_.feedback_period_moving;
      }
      continue;
    }
    if (now >= deadline) break;
    // Between polls: listen for asynchronous `!P`/`!T` and unsolicited text.
    if (!read_some(to_ms(std::min(deadline, next_feedback_) - now))) {
      lose_link(last_error_);
      continue;
    }
    if (!pending_.empty()) {
      ++stats_.mismatches;  // a reply without a question: late, or the unit talks on its own
      health_.garbage();
      pending_.clear();
    }
  }
  out = state_;
  return fresh;
}

std::int32_t PtuDriver::clamp_position(std::int32_t pos, std::int32_t lo, std::int32_t hi,
                                       std::string_view axis) {
  if (pos >= lo && pos <= hi) return pos;
  // Never commanded outside its limits, whatever a plan says.
  ++stats_.position_clamps;
  const std::int32_t c = std::clamp(pos, lo, hi);
  if (stats_.position_clamps % kClampLogEvery == 1) {
    log()->warn("PTU {} target {} pos outside the unit's limits [{}, {}]; clamped to {} ({} "
                "clamps so far)",
                axis, pos, lo, hi, c, stats_.position_clamps);
  }
  return c;
}

std::int32_t PtuDriver::clamp_speed(double speed_rad_s, const AxisScale& scale, std::int32_t lo,
                                    std::int32_t hi, std::string_view axis) {
  const double want = std::round(scale.to_pos_exact(speed_rad_s));
  const double got = std::clamp(want, static_cast<double>(std::max(lo, 1)), static_cast<double>(hi));
  if (want != got) {
    // PS outside PL..PU is refused by the unit (B4, D46-20): clamp here, say so once per speed.
    ++stats_.speed_clamps;
    const std::pair<char, std::int32_t> key{axis[0], static_cast<std::int32_t>(
                                                         std::clamp(want, -2e9, 2e9))};
    if (std::find(logged_speed_clamps_.begin(), logged_speed_clamps_.end(), key) ==
        logged_speed_clamps_.end()) {
      if (logged_speed_clamps_.size() < 64) logged_speed_clamps_.push_back(key);
      log()->warn("{} speed {:.0f}°/s limited to {:.0f}°/s by the unit ({} pos/s, bounds [{}, {}])",
                  axis, rad_to_deg(speed_rad_s), rad_to_deg(scale.to_rad(got)), got, lo, hi);
    }
  }
  return static_cast<std::int32_t>(got);
}

void PtuDriver::move_to(double pan_rad, double tilt_rad, double speed_rad_s, std::uint32_t seq,
                        std::string_view what) {
  if (!std::isfinite(pan_rad) || !std::isfinite(tilt_rad)) {
    ++stats_.failures;
    log()->warn("PTU {} #{} with a non-finite target ignored", what, seq);
    return;
  }
  const std::int32_t pan = clamp_position(unit_.scale.pan.to_pos(pan_rad), unit_.pan_min_pos,
                                          unit_.pan_max_pos, "pan");
  const std::int32_t tilt = clamp_position(unit_.scale.tilt.to_pos(tilt_rad), unit_.tilt_min_pos,
                                           unit_.tilt_max_pos, "tilt");
  std::vector<Request> q;
  std::optional<std::int32_t> ps, ts;
  // speed <= 0 (or NaN): keep the unit's current desired speed.
  if (std::isfinite(speed_rad_s) && speed_rad_s > 0.0) {
    ps = clamp_speed(speed_rad_s, unit_.scale.pan, unit_.pan_lower_speed_pos_s,
                     unit_.pan_upper_speed_pos_s, "pan");
    ts = clamp_speed(speed_rad_s, unit_.scale.tilt, unit_.tilt_lower_speed_pos_s,
                     unit_.tilt_upper_speed_pos_s, "tilt");
    // The speed first: PS/TS are on the fly and apply to the move that follows (B4).
    if (ps != pan_speed_sent_) q.push_back({Op::kPanSpeed, ps});
    if (ts != tilt_speed_sent_) q.push_back({Op::kTiltSpeed, ts});
  }
  q.push_back({Op::kPanPosition, pan});
  q.push_back({Op::kTiltPosition, tilt});
  const Exchange ex = exchange_with_retry(q);
  if (ex.outcome != Outcome::kOk) {
    pan_speed_sent_.reset();  // unknown what the unit took
    tilt_speed_sent_.reset();
    log()->warn("PTU {} #{} not confirmed ({})", what, seq,
                ex.outcome == Outcome::kTimeout ? "timeout" : ex.outcome == Outcome::kMismatch
                                                                  ? "reply mismatch"
                                                                  : "link lost");
    return;
  }
  bool refused = false;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Reply& r = ex.replies[i];
    if (r.kind != ReplyKind::kFailure) {
      if (q[i].op == Op::kPanSpeed) pan_speed_sent_ = ps;
      if (q[i].op == Op::kTiltSpeed) tilt_speed_sent_ = ts;
      continue;
    }
    refused = true;
    log()->warn("PTU refused {}{}: '! {}'", mnemonic(q[i].op), *q[i].value, r.text);
  }
  if (refused) {
    // Our copy of the limits disagrees with the unit (a reset it did on its own?): ask again.
    PtuUnitInfo info;
    if (query_unit(info)) unit_ = std::move(info);
    pan_speed_sent_.reset();
    tilt_speed_sent_.reset();
    return;
  }
  ++stats_.commands_sent;
  state_.last_seq = seq;
  pan_target_pos_ = pan;
  tilt_target_pos_ = tilt;
  target_pending_ = pan != pan_pos_ || tilt != tilt_pos_;
  move_started_ = clock_.now();
  // Report the start of the motion at the fast feedback rate.
  next_feedback_ = std::min(next_feedback_, clock_.now() + options_.feedback_period_moving);
}

void PtuDriver::command(const PtuCommand& cmd) {
  if (!connected_) {
    ++stats_.commands_dropped;
    if (stats_.commands_dropped % kClampLogEvery == 1)
      log()->warn("PTU not connected; command #{} dropped ({} so far)", cmd.seq,
                  stats_.commands_dropped);
    return;
  }
  switch (cmd.kind) {
    case PtuCommand::Kind::kMoveTo:
      if (cmd.start_meter) {
        state_.meter = PtuMeter{};
        state_.meter.seq = cmd.seq;
        state_.meter.pan_min_rad = state_.meter.pan_max_rad = state_.pan_rad;
        // Speeds of this move are measured from the last sample before it (where it starts)
        // on; older samples belong to the head's earlier motions.
        meter_ring_n_ = std::min<std::size_t>(meter_ring_n_, 1);
      }
      move_to(cmd.pan_rad, cmd.tilt_rad, cmd.speed_rad_s, cmd.seq, "move");
      return;
    case PtuCommand::Kind::kHome:
      // Home is a plain move to 0,0 — `R` is a ~30 s recalibration (Part C #15).
      move_to(0.0, 0.0, cmd.speed_rad_s, cmd.seq, "home");
      return;
    case PtuCommand::Kind::kHalt: {
      // B6: `H` decelerates both axes to a stop and answers `*`.
      const Exchange ex = exchange_with_retry({{Op::kHalt, {}}});
      if (ex.outcome == Outcome::kOk && ex.replies[0].kind == ReplyKind::kSuccess) {
        ++stats_.commands_sent;
        state_.last_seq = cmd.seq;
        target_pending_ = false;
        next_feedback_ = std::min(next_feedback_, clock_.now() + options_.feedback_period_moving);
      }
      return;
    }
  }
}

bool PtuDriver::recalibrate() {
  if (!connected_) return false;
  reset_seen_ = false;
  pending_.clear();
  if (!write_bytes(encode_command(Op::kReset))) {
    lose_link(last_error_);
    return false;
  }
  // B3/B7: no replies while the axes re-home, then `!T!T!P!P*`.
  const Nanos deadline = clock_.now() + options_.reset_timeout;
  while (!reset_seen_ && clock_.now() < deadline) {
    if (!read_some(milliseconds{200})) {
      lose_link(last_error_);
      return false;
    }
  }
  if (!reset_seen_) {
    log()->warn("PTU reset: no !T!T!P!P* within {:.0f} s", to_seconds(options_.reset_timeout));
    resync();
    return false;
  }
  resync();
  // Limits are "determined upon unit reset" (D46-16): read everything again.
  PtuUnitInfo info;
  if (!query_unit(info)) return false;
  unit_ = std::move(info);
  pan_speed_sent_.reset();
  tilt_speed_sent_.reset();
  have_sample_ = false;
  target_pending_ = false;
  echo_lines_at_up_ = parser_.counters().echo_lines;
  return read_position(true);
}

}  // namespace eyecontact::ptu
