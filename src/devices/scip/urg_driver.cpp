#include "eyecontact/devices/scip/urg_driver.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"

namespace eyecontact::scip {

namespace {

using std::chrono::duration_cast;
using std::chrono::milliseconds;

// Sensor timer period: 2^24 ms (A7); half of it decides "forward" vs "backward" on unwrap.
constexpr std::int64_t kTimerPeriodMs = std::int64_t{kUrg04lxTimerMask} + 1;
constexpr std::uint32_t kTimerHalfMs = (kUrg04lxTimerMask + 1) / 2;
// urg_c reads up to 3 blocks looking for QT's reply while the sensor still streams (A9).
constexpr int kMaxBlocksBeforeQt = 3;
constexpr int kModeProbeAttempts = 4;  // QT, [SCIP2.0 | TM2 | drain], QT, ...
// The longest link read while streaming: bounds how late silence is noticed.
constexpr milliseconds kMaxStreamRead{100};
// How far the scans may put the offset before TM's (half a TM round trip, rounding to 1 ms).
constexpr Nanos kTmTolerance = std::chrono::milliseconds(10);

milliseconds ceil_ms(Nanos d) {
  if (d <= Nanos{0}) return milliseconds{0};
  return std::chrono::ceil<milliseconds>(d);
}

std::string request_text(const Request& r) {
  std::string s = encode_request(r);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace

// ----- SensorClockMapper --------------------------------------------------------------------

void SensorClockMapper::reset() {
  offset_.reset();
  window_.clear();
  next_ = 0;
  have_last_ = false;
  last_raw_ = 0;
  unwrapped_ms_ = 0;
  jump_run_ = 0;
}

SensorClockMapper::Result SensorClockMapper::map(std::uint32_t sensor_ms, Nanos host_receive,
                                                 Nanos scan_end_delay) {
  Result r;
  const std::uint32_t raw = sensor_ms & kUrg04lxTimerMask;
  if (!have_last_) {
    unwrapped_ms_ = raw;
    have_last_ = true;
  } else {
    const std::uint32_t delta = (raw - last_raw_) & kUrg04lxTimerMask;
    if (delta < kTimerHalfMs) {
      // Forward (the normal case); a smaller raw value means the 24-bit timer wrapped (A7).
      if (raw < last_raw_) {
        r.wrapped = true;
        ++wraps_;
      }
      unwrapped_ms_ += delta;
    } else {
      // Backwards: the timer was reset (RS, reboot) — the offset check below sees the jump.
      unwrapped_ms_ -= kTimerPeriodMs - delta;
    }
  }
  last_raw_ = raw;
  const Nanos sensor = milliseconds(unwrapped_ms_);
  const Nanos sample = host_receive - sensor - scan_end_delay;
  const auto push = [&] {
    if (window_.size() < std::max<std::size_t>(config_.window, 1)) {
      window_.push_back(sample);
    } else {
      window_[next_] = sample;
      next_ = (next_ + 1) % window_.size();
    }
    offset_ = *std::min_element(window_.begin(), window_.end());
  };
  if (!offset_) {
    push();
  } else if (sample - *offset_ > config_.max_jump || *offset_ - sample > config_.max_jump) {
    // An offset that moved by more than max_jump is not latency (Part C #7: "−402 s latency").
    if (++jump_run_ >= config_.jumps_to_recalibrate) {
      window_.clear();
      next_ = 0;
      offset_.reset();
      jump_run_ = 0;
      push();
      r.recalibrated = true;
    } else {
      r.rejected = true;
    }
  } else {
    jump_run_ = 0;
    push();
  }
  r.stamp = sensor + *offset_;
  return r;
}

// ----- UrgDriver ----------------------------------------------------------------------------

std::string_view to_string(UrgDriver::State s) {
  switch (s) {
    case UrgDriver::State::kDisconnected: return "disconnected";
    case UrgDriver::State::kConnecting: return "connecting";
    case UrgDriver::State::kStreaming: return "streaming";
  }
  return "?";
}

UrgDriver::UrgDriver(std::unique_ptr<serial::Link> link, Clock& clock, UrgDriverConfig config)
    : link_(std::move(link)),
      clock_(clock),
      config_(std::move(config)),
      backoff_(config_.backoff_initial),
      mapper_(config_.clock_mapping) {
  if (!link_) throw std::invalid_argument("UrgDriver needs a link");
  next_attempt_ = clock_.now();
  open_capture();
}

UrgDriver::~UrgDriver() {
  close();
  close_capture();
}

void UrgDriver::open_capture() {
  if (config_.capture_path.empty()) return;
  capture_ = std::fopen(config_.capture_path.c_str(), "wb");
  const std::string times = config_.capture_path + ".times";
  capture_times_ = std::fopen(times.c_str(), "w");
  if (!capture_ || !capture_times_) {
    logging::get("laser")->error("cannot write the raw capture {} / {}: {}",
                                 config_.capture_path, times, std::strerror(errno));
    close_capture();
  }
}

void UrgDriver::close_capture() {
  if (capture_) std::fclose(capture_);
  if (capture_times_) std::fclose(capture_times_);
  capture_ = nullptr;
  capture_times_ = nullptr;
}

void UrgDriver::capture(const char* data, std::size_t n, Nanos t) {
  if (!capture_) return;
  // The side file says when each chunk arrived: "byte_offset host_time_ns" per read.
  std::fprintf(capture_times_, "%llu %lld\n", static_cast<unsigned long long>(capture_offset_),
               static_cast<long long>(t.count()));
  std::fwrite(data, 1, n, capture_);
  capture_offset_ += n;
}

UrgDriver::State UrgDriver::state() const {
  std::lock_guard lock(mutex_);
  return published_state_;
}
UrgDriver::Stats UrgDriver::stats() const {
  std::lock_guard lock(mutex_);
  return published_;
}
std::string UrgDriver::last_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}
std::optional<VersionInfo> UrgDriver::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}
std::optional<SensorParams> UrgDriver::params() const {
  std::lock_guard lock(mutex_);
  return params_;
}
std::optional<SensorState> UrgDriver::sensor_state() const {
  std::lock_guard lock(mutex_);
  return sensor_state_;
}
std::optional<Nanos> UrgDriver::calibrated_offset() const {
  std::lock_guard lock(mutex_);
  return calibrated_offset_;
}
std::optional<Nanos> UrgDriver::clock_offset() const {
  std::lock_guard lock(mutex_);
  return clock_offset_;
}

void UrgDriver::set_error(std::string msg) {
  std::lock_guard lock(mutex_);
  error_ = std::move(msg);
}

void UrgDriver::publish_stats() {
  const ReplyParser::Stats& p = parser_.stats();
  stats_.bad_sum_lines = p.bad_sum;
  stats_.bad_status_lines = p.bad_status;
  stats_.garbage_lines = p.garbage_lines;
  stats_.overlong = p.overlong_lines + p.overlong_replies;
  stats_.discarded_bytes = p.discarded_bytes;
  stats_.sum_warnings = p.sum_warnings;
  stats_.hardware_errors = p.hardware_errors;
  std::lock_guard lock(mutex_);
  published_ = stats_;
  published_state_ = state_;
  clock_offset_ = mapper_.offset();
}

void UrgDriver::set_state(State s, std::string_view why) {
  if (s == state_) return;
  auto log = logging::get("laser");
  // One line per state change (Part C #4: reconnects must be visible, but not a flood).
  if (s == State::kStreaming) {
    log->info("{}: streaming ({})", link_->describe(), why);
  } else if (s == State::kDisconnected && state_ == State::kStreaming) {
    log->warn("{}: lost ({}); reconnecting", link_->describe(), why);
  } else {
    log->debug("{}: {} ({})", link_->describe(), to_string(s), why);
  }
  state_ = s;
  publish_stats();
}

serial::ReadStatus UrgDriver::pump(milliseconds timeout) {
  if (rx_begin_ == rx_end_) rx_begin_ = rx_end_ = 0;
  if (rx_end_ == rx_.size()) {
    std::memmove(rx_.data(), rx_.data() + rx_begin_, rx_end_ - rx_begin_);
    rx_end_ -= rx_begin_;
    rx_begin_ = 0;
  }
  const auto r = link_->read(std::span<char>(rx_.data() + rx_end_, rx_.size() - rx_end_), timeout);
  if (r.status == serial::ReadStatus::kData) {
    rx_time_ = clock_.now();
    capture(rx_.data() + rx_end_, r.n, rx_time_);
    rx_end_ += r.n;
    stats_.bytes_received += r.n;
  } else if (r.status == serial::ReadStatus::kClosed) {
    ++stats_.link_closed;
  } else if (r.status == serial::ReadStatus::kError) {
    ++stats_.link_errors;
  }
  return r.status;
}

bool UrgDriver::next_reply() {
  while (rx_begin_ < rx_end_) {
    rx_begin_ += parser_.feed(std::span<const char>(rx_.data() + rx_begin_, rx_end_ - rx_begin_));
    if (parser_.has_reply()) return true;
  }
  return false;
}

bool UrgDriver::send(const Request& r) {
  std::string text;
  try {
    text = encode_request(r);
  } catch (const std::invalid_argument& e) {
    // Only reachable through PP values we failed to validate: refuse, don't throw.
    set_error(fmt::format("cannot encode {}: {}", to_string(r.command), e.what()));
    return false;
  }
  if (!link_->write(text, milliseconds(500))) {
    ++stats_.link_errors;
    set_error(fmt::format("{}: {}", link_->describe(), link_->error()));
    return false;
  }
  return true;
}

UrgDriver::Await UrgDriver::await_reply(std::string_view echo, int max_foreign) {
  const Nanos deadline = clock_.now() + config_.command_deadline;
  bool any_bytes = false;
  int& foreign = last_foreign_;
  foreign = 0;
  for (;;) {
    while (next_reply()) {
      if (parser_.reply().echo() == echo) return Await::kGot;
      // Another reply (a scan block still in flight, A9) — not ours.
      ++foreign;
      if (is_streaming_command(parser_.reply().command())) ++stats_.unexpected_replies;
      if (foreign > max_foreign) return Await::kTooManyForeign;
    }
    const Nanos now = clock_.now();
    if (now >= deadline) return any_bytes ? Await::kNoMatch : Await::kSilent;
    const auto st = pump(std::min(config_.reply_gap, ceil_ms(deadline - now)));
    if (st == serial::ReadStatus::kData) {
      any_bytes = true;
    } else if (st == serial::ReadStatus::kTimeout) {
      return any_bytes ? Await::kNoMatch : Await::kSilent;
    } else {
      set_error(fmt::format("{}: {}", link_->describe(),
                            link_->error().empty() ? "device went away" : link_->error()));
      return Await::kLinkDown;
    }
  }
}

bool UrgDriver::command(const Request& r, std::string_view what) {
  const std::string echo = request_text(r);
  if (!send(r)) return false;
  const Await a = await_reply(echo, kMaxBlocksBeforeQt);
  if (a != Await::kGot) {
    if (a != Await::kLinkDown)
      set_error(fmt::format("{}: no reply to {} ({})", link_->describe(), what,
                            a == Await::kSilent ? "silence" : "unexpected data"));
    return false;
  }
  const Status& st = parser_.reply().status();
  if (!st.ok() || !parser_.reply().status_sum_ok()) {
    set_error(fmt::format("{}: {} answered with status {}", link_->describe(), what, st.text()));
    return false;
  }
  return true;
}

bool UrgDriver::probe_mode() {
  std::vector<unsigned> rates = config_.bit_rates;
  if (rates.empty()) rates.push_back(0);  // 0: keep the link's rate
  const std::string qt = request_text(Request::simple(Command::kQT));
  for (unsigned rate : rates) {
    if (rate != 0 && !link_->set_baud(rate)) continue;
    for (int attempt = 0; attempt < kModeProbeAttempts; ++attempt) {
      link_->drain_input();
      parser_.reset();
      rx_begin_ = rx_end_ = 0;
      if (!send(Request::simple(Command::kQT))) return false;
      const Await a = await_reply(qt, kMaxBlocksBeforeQt);
      if (a == Await::kLinkDown) return false;
      if (a == Await::kSilent) {
        set_error(fmt::format("{}: no answer to QT{}", link_->describe(),
                              rate ? fmt::format(" at {} bit/s", rate) : std::string()));
        break;  // try the next bit rate (A3: silence → next rate)
      }
      if (a != Await::kGot) {
        // Echo mismatch: the sensor is still streaming MD/MS; QT again after a drain (A3, A9).
        ++stats_.stream_stops;
        set_error(fmt::format("{}: sensor keeps streaming; QT not answered", link_->describe()));
        continue;
      }
      // Scan blocks before QT's reply: the sensor was still streaming and QT stopped it (A9).
      if (last_foreign_ > 0) ++stats_.stream_stops;
      const Status st = parser_.reply().status();
      if (st.one_char) {
        // SCIP 1.1 (the URG-04LX's power-up mode, A5, Part C #1): switch to 2.0, then QT again.
        ++stats_.scip11_switches;
        const std::string sw = request_text(Request::simple(Command::kScip20));
        if (!send(Request::simple(Command::kScip20))) return false;
        if (await_reply(sw, kMaxBlocksBeforeQt) != Await::kGot) {
          set_error(fmt::format("{}: sensor in SCIP 1.1 did not accept SCIP2.0",
                                link_->describe()));
        }
        continue;
      }
      if (st == kStatusUndefined) {
        // 0E to QT: time-adjust mode (A3); leave it with TM2, then QT again.
        ++stats_.tm_mode_exits;
        const std::string tm2 = request_text(Request::tm(2));
        if (!send(Request::tm(2))) return false;
        (void)await_reply(tm2, kMaxBlocksBeforeQt);
        continue;
      }
      if (st.ok()) {
        if (rate != 0)
          logging::get("laser")->debug("{}: answers at {} bit/s", link_->describe(), rate);
        return true;
      }
      set_error(fmt::format("{}: QT answered with status {}", link_->describe(), st.text()));
    }
  }
  return false;
}

bool UrgDriver::start_up() {
  parser_.reset();
  rx_begin_ = rx_end_ = 0;
  connect_fault_ = DeviceFault::kOpenFailed;
  // A link opened already (the daemon takes its ports at start-up, to refuse a busy one) is used
  // as it is: reopening would let go of the port's lock for a moment.
  if (!link_->is_open() && !link_->open()) {
    if (link_->busy()) {
      // Another process owns the port (a second daemon, a probe): retried with the backoff.
      ++stats_.busy;
      connect_fault_ = DeviceFault::kBusy;
    } else {
      ++stats_.open_failures;
    }
    set_error(link_->error());
    return false;
  }
  connect_fault_ = DeviceFault::kSilent;  // opened, but no usable answer (yet)
  if (!probe_mode()) return false;

  // PP: what the sensor says about itself is what we use (nothing about the sensor is hard-coded).
  if (!command(Request::simple(Command::kPP), "PP")) return false;
  auto pp = decode_pp(parser_.reply());
  if (!pp) {
    set_error(fmt::format("{}: PP reply unreadable", link_->describe()));
    return false;
  }
  if (pp->ares <= 0 || pp->scan_rpm <= 0 || pp->amin < 0 || pp->amax < pp->amin ||
      pp->amax >= static_cast<int>(LaserScan::kMaxSteps) || pp->dmax_mm <= pp->dmin_mm) {
    set_error(fmt::format("{}: implausible PP (ARES {}, AMIN {}, AMAX {}, SCAN {})",
                          link_->describe(), pp->ares, pp->amin, pp->amax, pp->scan_rpm));
    return false;
  }
  // VV and II: identity and health. Their sums may be wrong on real units (A2, docs/protocols.md Part C).
  std::optional<VersionInfo> vv;
  if (command(Request::simple(Command::kVV), "VV")) vv = decode_vv(parser_.reply());
  if (!vv) logging::get("laser")->warn("{}: VV unreadable; continuing", link_->describe());
  std::optional<SensorState> ii;
  if (command(Request::simple(Command::kII), "II")) ii = decode_ii(parser_.reply());
  if (!ii) logging::get("laser")->warn("{}: II unreadable; continuing", link_->describe());

  // TM0, TM1 × n, TM2 (A9): host − sensor offset from the sample with the shortest round trip.
  std::optional<Nanos> tm_offset;
  std::uint32_t tm_raw_ms = 0;
  if (config_.calibrate_clock && config_.tm_samples > 0 &&
      command(Request::tm(0), "TM0")) {
    Nanos best_rtt = Nanos::max();
    for (int i = 0; i < config_.tm_samples; ++i) {
      const Nanos t0 = clock_.now();
      if (!command(Request::tm(1), "TM1")) break;
      const Nanos t1 = clock_.now();
      const auto ms = decode_tm1(parser_.reply());
      if (!ms) continue;
      if (t1 - t0 < best_rtt) {
        best_rtt = t1 - t0;
        tm_offset = t0 + (t1 - t0) / 2 - milliseconds(*ms);
        tm_raw_ms = *ms;
      }
    }
    if (!command(Request::tm(2), "TM2")) return false;
  }

  // MD stream: amin..amax by default (A5, A7). Unlimited scans until QT.
  ScanParams p;
  p.start = static_cast<std::uint16_t>(config_.start_step >= 0 ? config_.start_step : pp->amin);
  p.end = static_cast<std::uint16_t>(config_.end_step >= 0 ? config_.end_step : pp->amax);
  p.cluster = static_cast<std::uint8_t>(std::clamp(config_.cluster, 0, 99));
  p.interval = static_cast<std::uint8_t>(std::clamp(config_.scan_interval, 0, 9));
  p.count = 0;
  const Request md = Request::md(p);
  if (!command(md, "MD")) return false;
  stream_echo_ = request_text(md);
  stream_params_ = p;
  // The block leaves the sensor after the revolution reached the last requested step: that much
  // of every (host receive − sensor time) sample is not transport latency (A7, A8).
  const Nanos period = duration_cast<Nanos>(std::chrono::duration<double>(60.0 / pp->scan_rpm));
  scan_end_delay_ = period * (p.end + 1) / pp->ares;
  mapper_.reset();
  tm_offset_ = tm_offset;
  tm_raw_ms_ = tm_raw_ms;
  connection_scans_ = 0;
  {
    std::lock_guard lock(mutex_);
    params_ = std::move(pp);
    if (vv) version_ = std::move(vv);
    if (ii) sensor_state_ = std::move(ii);
    calibrated_offset_ = tm_offset;
  }
  return true;
}

bool UrgDriver::connect() {
  closed_ = false;
  set_state(State::kConnecting, "start-up");
  const bool ok = start_up();
  const Nanos now = clock_.now();
  if (ok) {
    ++stats_.connects;
    last_scan_time_ = now;
    backoff_armed_ = true;
    last_logged_error_.clear();
    garbage_noted_ = garbage_total();  // what start-up threw away is not stream garbage
    bad_status_at_last_scan_ = stats_.dropped_bad_status;
    set_error({});
    set_state(State::kStreaming, fmt::format("{} {}, {}", params_ ? params_->model : "?",
                                             version_ ? version_->serial : "?", stream_echo_));
    return true;
  }
  ++stats_.connect_failures;
  health_.down(connect_fault_);
  link_->close();
  next_attempt_ = now + backoff_;
  backoff_ = std::min(backoff_ * 2, config_.backoff_max);
  const std::string err = last_error();
  // Log a failure once per distinct reason (an unplugged sensor must not flood the log).
  if (err != last_logged_error_) {
    logging::get("laser")->warn("connect failed: {}{}", err,
                                config_.reconnect ? "; retrying with backoff" : "");
    last_logged_error_ = err;
  }
  set_state(State::kDisconnected, err);
  publish_stats();
  return false;
}

std::uint64_t UrgDriver::garbage_total() const {
  const ReplyParser::Stats& p = parser_.stats();
  return stats_.dropped_bad_sum + stats_.dropped_bad_status + stats_.dropped_malformed +
         stats_.unexpected_replies + p.garbage_lines + p.overlong_lines + p.overlong_replies;
}

void UrgDriver::note_garbage() {
  const std::uint64_t total = garbage_total();
  if (total > garbage_noted_ && state_ == State::kStreaming) health_.garbage(total - garbage_noted_);
  garbage_noted_ = total;
}

void UrgDriver::disconnect(std::string_view why, bool count_reconnect, DeviceFault fault) {
  health_.down(fault);
  link_->close();
  parser_.reset();
  rx_begin_ = rx_end_ = 0;
  if (count_reconnect) ++stats_.reconnects;
  next_attempt_ = clock_.now() + backoff_;
  // A connection that never delivered a scan does not count as working: keep backing off, so
  // that a sensor which accepts MD and then only sends garbage cannot cause a storm (Part C #4).
  if (backoff_armed_) backoff_ = std::min(backoff_ * 2, config_.backoff_max);
  set_error(std::string(why));
  set_state(State::kDisconnected, why);
}

bool UrgDriver::handle_stream_reply(LaserScan& out) {
  const Reply& reply = parser_.reply();
  if (!is_streaming_command(reply.command())) {
    ++stats_.unexpected_replies;
    return false;
  }
  const DecodeError err = decode_scan(reply, out);
  switch (err) {
    case DecodeError::kNone: break;
    case DecodeError::kNotIntact: ++stats_.dropped_bad_sum; return false;
    case DecodeError::kBadStatus: ++stats_.dropped_bad_status; return false;
    case DecodeError::kNotAScan: ++stats_.unexpected_replies; return false;
    default: ++stats_.dropped_malformed; return false;
  }
  const auto m = mapper_.map(out.sensor_ms, rx_time_, scan_end_delay_);
  if (m.wrapped) ++stats_.timer_wraps;
  if (m.rejected) ++stats_.clock_outliers;
  if (m.recalibrated) {
    ++stats_.clock_recalibrations;
    logging::get("laser")->warn("{}: sensor clock jumped by > {} s; offset recalibrated",
                                link_->describe(), to_seconds(config_.clock_mapping.max_jump));
  }
  // With a TM calibration the stamp is sensor time + TM's offset (good to half a TM round trip);
  // the window minimum then only checks it: their difference is the fixed delay between the
  // last step and the block's arrival, which must be small and non-negative (Part C #7). A
  // calibration that fails the check is dropped for the window minimum (which carries that
  // fixed delay in its stamps). Without TM the window minimum is the offset.
  Nanos stamp = m.stamp;
  if (++connection_scans_ == 1 && tm_offset_ && out.sensor_ms < tm_raw_ms_) {
    *tm_offset_ += milliseconds(kTimerPeriodMs);  // the timer wrapped between TM1 and this scan
  }
  if (tm_offset_ && mapper_.offset()) {
    const Nanos delay = *mapper_.offset() - *tm_offset_;
    if (delay > -kTmTolerance && delay < config_.clock_mapping.max_jump) {
      stamp = milliseconds(mapper_.unwrapped_ms()) + *tm_offset_;
      stats_.clock_bias_us = duration_cast<std::chrono::microseconds>(delay).count();
    } else {
      ++stats_.clock_outliers;
      logging::get("laser")->warn("{}: TM calibration disagrees with the scans by {:.3f} s; "
                                  "using the scans alone",
                                  link_->describe(), to_seconds(delay));
      tm_offset_.reset();
      stats_.clock_bias_us = 0;
    }
  }
  out.stamp = std::min(stamp, rx_time_);
  out.received = rx_time_;
  out.seq = seq_++;
  stats_.last_receive_delay_us =
      duration_cast<std::chrono::microseconds>(rx_time_ - out.stamp).count();
  last_scan_time_ = rx_time_;
  ++stats_.scans;
  if (backoff_armed_) {
    backoff_ = config_.backoff_initial;  // this connection works: the next loss retries quickly
    backoff_armed_ = false;
  }
  bad_status_at_last_scan_ = stats_.dropped_bad_status;
  health_.up();
  return true;
}

bool UrgDriver::read(LaserScan& out, milliseconds timeout) {
  const Nanos deadline = clock_.now() + timeout;
  bool polled = false;
  for (;;) {
    Nanos now = clock_.now();
    if (state_ != State::kStreaming) {
      const bool may_connect = !closed_ && (config_.reconnect || stats_.connects == 0);
      if (may_connect && now >= next_attempt_) {
        connect();
        continue;
      }
      if (now >= deadline || !may_connect) {
        publish_stats();
        return false;
      }
      clock_.sleep_until(std::min(next_attempt_, deadline));
      continue;
    }
    while (next_reply()) {
      const bool got = handle_stream_reply(out);
      note_garbage();
      if (got) {
        publish_stats();
        return true;
      }
    }
    now = clock_.now();
    if (now - last_scan_time_ > config_.silence_timeout) {
      ++stats_.silences;
      // A sensor answering with a hardware error (50..97) only is broken, not silent.
      const bool broken = stats_.dropped_bad_status > bad_status_at_last_scan_;
      disconnect(fmt::format("no scan for {:.1f} s", to_seconds(now - last_scan_time_)),
                 config_.reconnect, broken ? DeviceFault::kHardware : DeviceFault::kSilent);
      continue;
    }
    // read(…, 0 ms) polls: one look at what the link holds now, without waiting (lockstep).
    const bool poll_now = timeout.count() == 0 && !polled;
    if (now >= deadline && !poll_now) {
      publish_stats();
      return false;
    }
    polled = true;
    const Nanos wait =
        std::min({deadline - now, last_scan_time_ + config_.silence_timeout - now,
                  Nanos(kMaxStreamRead)});
    const auto st = pump(poll_now ? milliseconds(0) : std::max(ceil_ms(wait), milliseconds(1)));
    if (st == serial::ReadStatus::kClosed || st == serial::ReadStatus::kError) {
      disconnect(link_->error().empty() ? "device went away" : link_->error(),
                 config_.reconnect,
                 st == serial::ReadStatus::kClosed || !link_->present() ? DeviceFault::kUnplugged
                                                                         : DeviceFault::kIoError);
    }
  }
}

void UrgDriver::close() {
  if (link_->is_open()) {
    // QT stops the stream and the laser (A5); its reply comes after blocks in flight (A9).
    if (send(Request::simple(Command::kQT))) {
      (void)await_reply(request_text(Request::simple(Command::kQT)), kMaxBlocksBeforeQt + 1);
    }
    link_->close();
  }
  parser_.reset();
  rx_begin_ = rx_end_ = 0;
  closed_ = true;
  if (capture_) std::fflush(capture_);
  if (capture_times_) std::fflush(capture_times_);
  if (state_ != State::kDisconnected) {
    logging::get("laser")->info("{}: closed", link_->describe());
    state_ = State::kDisconnected;
  }
  publish_stats();
}

}  // namespace eyecontact::scip
