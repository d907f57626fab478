#include "eyecontact/devices/scip/urg_model.hpp"

#include <algorithm>
#include <cstdio>

#include "eyecontact/devices/scip/encoding.hpp"

namespace eyecontact::scip {

namespace {

Status status_of_number(int n) {
  return Status::two(static_cast<char>('0' + n / 10), static_cast<char>('0' + n % 10));
}
bool is_hardware_code(int n) { return n >= 50 && n <= 97; }  // A3

// Printable noise that is never CR/LF, for the garbage-injection fault.
constexpr char kNoiseFirst = 0x21;
constexpr char kNoiseLast = 0x7E;

}  // namespace

void ConstantRange::fill(std::span<std::uint16_t> ranges_by_step, Nanos /*scan_start*/) {
  std::fill(ranges_by_step.begin(), ranges_by_step.end(), range_mm_);
}

void FunctionRange::fill(std::span<std::uint16_t> ranges_by_step, Nanos scan_start) {
  for (std::size_t s = 0; s < ranges_by_step.size(); ++s) {
    ranges_by_step[s] = fn_(static_cast<int>(s), scan_start);
  }
}

UrgModel::UrgModel(UrgModelConfig config, RangeSource& scene)
    : config_(std::move(config)),
      scene_(scene),
      rng_(config_.seed),
      scip2_(config_.boot_in_scip2),
      timer_origin_(config_.boot_time),
      timer_at_origin_ms_(config_.boot_timer_ms & kUrg04lxTimerMask),
      ranges_by_step_(kUrg04lxStepCount, 0),
      values_(kUrg04lxStepCount, 0) {
  scratch_.reserve(4096);
  output_.reserve(8192);
}

std::uint32_t UrgModel::timer_ms(Nanos now) const {
  const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(now - timer_origin_);
  const std::int64_t ms = std::max<std::int64_t>(elapsed.count(), 0);
  return static_cast<std::uint32_t>((timer_at_origin_ms_ + static_cast<std::uint64_t>(ms)) &
                                    kUrg04lxTimerMask);
}

bool UrgModel::chance(double p) {
  if (p <= 0.0) return false;
  // 53 random bits → [0, 1): the same sequence on every standard library, unlike
  // std::uniform_real_distribution.
  const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  return u < p;
}

Nanos UrgModel::revolution_start_at_or_after(Nanos t) const {
  const Nanos since_boot = std::max(t - config_.boot_time, Nanos{0});
  const auto k = (since_boot.count() + kUrg04lxScanPeriod.count() - 1) / kUrg04lxScanPeriod.count();
  return config_.boot_time + k * kUrg04lxScanPeriod;
}

std::string UrgModel::take_output() {
  std::string out;
  out.swap(output_);
  output_.reserve(8192);
  return out;
}

void UrgModel::emit(std::string_view reply) {
  if (faults_.silent) {
    stats_.silent_bytes_suppressed += reply.size();
    return;
  }
  if (chance(faults_.garbage_probability)) {
    const int max_chars = std::max(1, faults_.garbage_max_chars);
    const auto len = 1 + static_cast<int>(rng_() % static_cast<std::uint64_t>(max_chars));
    for (int i = 0; i < len; ++i) {
      output_ += static_cast<char>(kNoiseFirst +
                                   static_cast<int>(rng_() % (kNoiseLast - kNoiseFirst + 1)));
    }
    output_ += '\n';
    ++stats_.garbage_lines_injected;
  }
  if (faults_.drop_byte_probability <= 0.0) {
    output_ += reply;
    return;
  }
  for (char c : reply) {
    if (chance(faults_.drop_byte_probability)) {
      ++stats_.bytes_dropped;
    } else {
      output_ += c;
    }
  }
}

void UrgModel::receive(std::span<const char> bytes, Nanos now) {
  advance(now);
  if (faults_.silent) return;  // an unplugged sensor hears nothing either
  framer_.feed(bytes, [&](std::string_view line) { handle_line(line, now); });
  stats_.overlong_requests = framer_.overlong_lines();
}

void UrgModel::advance(Nanos now) {
  while (streaming_ && next_scan_start_ + kUrg04lxScanPeriod <= now) {
    emit_scan_block(next_scan_start_);
  }
}

void UrgModel::stop_streaming() {
  streaming_ = false;
  laser_on_ = false;
}

void UrgModel::emit_scan_block(Nanos scan_start) {
  const int remaining_after = unlimited_ ? 0 : remaining_ - 1;
  // Per-scan echo carries the remaining scans, 00 for unlimited (A7).
  const std::string echo = scan_block_echo(stream_echo_, remaining_after);
  scratch_.clear();
  const int hw = faults_.hardware_error_status;
  if (is_hardware_code(hw)) {
    // A scan that could not be measured: echo + hardware status + empty line (A3, SCIP 2.0 specification p. 11).
    append_simple_reply(scratch_, echo, status_of_number(hw));
  } else {
    scene_.fill(ranges_by_step_, scan_start);
    const std::size_t n =
        cluster_ranges(ranges_by_step_, stream_request_.scan, kUrg04lxDminMm, values_);
    append_scan_reply(scratch_, echo, kStatusScanData, timer_ms(scan_start),
                      std::span<const std::uint16_t>(values_.data(), n),
                      range_width(stream_request_.command));
    const auto [data_begin, data_end] = apply_sum_faults();  // data_end: the final empty line
    if (data_end > data_begin + 2 && chance(faults_.truncate_probability)) {
      // Lost tail: cut anywhere inside the range lines (at least the last sum goes), then the
      // block ends (LF LF).
      const std::size_t cut =
          data_begin + 1 + static_cast<std::size_t>(rng_() % (data_end - data_begin - 2));
      scratch_.resize(cut);
      if (scratch_.back() != '\n') scratch_ += '\n';
      scratch_ += '\n';
      ++stats_.blocks_truncated;
    }
  }
  emit(scratch_);
  ++stats_.scan_blocks;
  next_scan_start_ += kUrg04lxScanPeriod * (stream_request_.scan.interval + 1);
  if (!unlimited_) {
    remaining_ = remaining_after;
    if (remaining_ <= 0) stop_streaming();  // laser off after the last scan (A5)
  }
}

std::pair<std::size_t, std::size_t> UrgModel::apply_sum_faults() {
  ++scan_replies_;
  ++stats_.scan_replies;
  bool nth = faults_.bad_scan_sum_every_nth > 0 &&
             scan_replies_ % static_cast<std::uint64_t>(faults_.bad_scan_sum_every_nth) == 0;
  // Lines 0..2 are echo, status, timestamp; range lines follow until the empty line.
  std::size_t pos = 0;
  for (int skip = 0; skip < 3; ++skip) pos = scratch_.find('\n', pos) + 1;
  const std::size_t data_begin = pos;
  while (pos < scratch_.size() && scratch_[pos] != '\n') {
    const std::size_t eol = scratch_.find('\n', pos);
    if (nth || chance(faults_.bad_data_sum_probability)) {
      char& s = scratch_[eol - 1];
      s = static_cast<char>(((s - 0x30 + 1) & 0x3F) + 0x30);  // any other valid sum char
      ++stats_.bad_sums_injected;
    }
    nth = false;  // the first data line carries the every-Nth fault
    pos = eol + 1;
  }
  return {data_begin, pos};
}

void UrgModel::handle_line(std::string_view line, Nanos now) {
  // NUL bytes before a command: urg_node sends one ahead of `SCIP2.0`. The SCIP 2.0 specification
  // says nothing about NUL; that urg_node brings real URG-04LX units up this way is why a unit
  // is believed to skip it. Model choice (not documented behaviour): leading NULs are dropped
  // before the line is read — not echoed, not part of the command — and a line of NULs only is
  // no request.
  while (!line.empty() && line.front() == '\0') line.remove_prefix(1);
  if (line.empty()) return;
  ++stats_.requests;
  scratch_.clear();
  if (!scip2_) {
    // SCIP 1.1 (boot state, A5/A10): only the switch is understood; everything else gets the
    // 1-char 'E' status urg_c's mode probe expects for QT (A3).
    if (line == to_string(Command::kScip20)) {
      scip2_ = true;
      append_simple_reply(scratch_, line, kStatusSwitched);
    } else {
      append_simple_reply(scratch_, line, kStatusScip11);
    }
    emit(scratch_);
    return;
  }
  const ParsedRequest p = parse_request(line);
  handle_scip2(line, p, now);
}

void UrgModel::handle_scip2(std::string_view line, const ParsedRequest& p, Nanos now) {
  const Request& r = p.request;
  // Time-adjust mode refuses everything but TM; urg_c expects 0E for QT there (A3, A10).
  if (tm_mode_ && r.command != Command::kTM) {
    append_simple_reply(scratch_, line, kStatusUndefined);
    emit(scratch_);
    return;
  }
  if (!p.ok()) {
    append_simple_reply(scratch_, line, p.status);
    emit(scratch_);
    return;
  }
  const int hw =
      is_hardware_code(faults_.hardware_error_status) ? faults_.hardware_error_status : 0;
  Status st = kStatusOk;
  switch (r.command) {
    case Command::kMD:
    case Command::kMS:
      handle_scan_request(line, r, now);
      return;
    case Command::kGD:
    case Command::kGS: {
      if (hw != 0) {
        st = status_of_number(hw);
        break;
      }
      if (!laser_on_) {
        st = kStatusLaserOff;  // A3: 10 = GD/GS while the laser is off
        break;
      }
      // The latest completed revolution.
      const Nanos since_boot = std::max(now - config_.boot_time, Nanos{0});
      const auto k = std::max<std::int64_t>(since_boot / kUrg04lxScanPeriod - 1, 0);
      const Nanos scan_start = config_.boot_time + k * kUrg04lxScanPeriod;
      scene_.fill(ranges_by_step_, scan_start);
      const std::size_t n = cluster_ranges(ranges_by_step_, r.scan, kUrg04lxDminMm, values_);
      append_scan_reply(scratch_, line, kStatusOk, timer_ms(scan_start),
                        std::span<const std::uint16_t>(values_.data(), n), range_width(r.command));
      (void)apply_sum_faults();  // a single scan counts for --bad-sum-every like a streamed one
      emit(scratch_);
      return;
    }
    case Command::kQT: stop_streaming(); break;
    case Command::kBM:
      // BM: 01 = laser malfunction, 02 = already on (A3).
      if (hw != 0) {
        st = Status::two('0', '1');
      } else if (laser_on_) {
        st = Status::two('0', '2');
      } else {
        laser_on_ = true;
      }
      break;
    case Command::kRS:
      // Reset: laser off, motor speed and bit rate to default, internal timer reset (A5).
      stop_streaming();
      bit_rate_ = kUrg04lxDefaultBitRate;
      motor_speed_ = 0;
      sensitivity_ = 0;
      timer_origin_ = now;
      timer_at_origin_ms_ = 0;
      break;
    case Command::kTM:
      // TM 02 = already in adjust mode, 03 = already out, 04 = time while not in it (A3).
      if (r.code == 0) {
        if (tm_mode_) {
          st = Status::two('0', '2');
        } else {
          tm_mode_ = true;
          stop_streaming();  // the laser is off in adjust mode (A5)
        }
      } else if (r.code == 1) {
        if (!tm_mode_) {
          st = Status::two('0', '4');
        } else {
          append_echo(scratch_, line);
          append_status(scratch_, kStatusOk);
          char t[4];
          encode(timer_ms(now), 4, t);
          append_data_line(scratch_, std::string_view(t, 4));
          scratch_ += '\n';
          emit(scratch_);
          return;
        }
      } else if (!tm_mode_) {
        st = Status::two('0', '3');
      } else {
        tm_mode_ = false;
      }
      break;
    case Command::kSS:
      // 03 = already at that rate (A3); the new rate applies after this reply (A5).
      if (r.bit_rate == bit_rate_) {
        st = Status::two('0', '3');
      } else {
        bit_rate_ = r.bit_rate;
      }
      break;
    case Command::kCR: {
      const int level = r.code == 99 ? 0 : r.code;  // 99 = back to the initial speed (A5)
      if (level == motor_speed_) {
        st = Status::two('0', '3');
      } else {
        motor_speed_ = level;
      }
      break;
    }
    case Command::kHS:
      if (r.code == sensitivity_) {
        st = Status::two('0', '2');
      } else {
        sensitivity_ = r.code;
      }
      break;
    case Command::kPP:
      append_pp_reply(scratch_, line, config_.identity);
      emit(scratch_);
      return;
    case Command::kVV: {
      append_vv_reply(scratch_, line, config_.identity);
      if (faults_.wrong_serial_sum) {
        // The URG-04LX's own SERI line carries a wrong sum (urg_c PR #4, A2).
        const std::size_t seri = scratch_.find("SERI:");
        const std::size_t eol = scratch_.find('\n', seri);
        if (seri != std::string::npos && eol != std::string::npos) {
          char& s = scratch_[eol - 1];
          s = static_cast<char>(((s - 0x30 + 1) & 0x3F) + 0x30);
        }
      }
      if (faults_.vv_extra_line) {
        // One line more than the five fields, after SERI (model choice of bytes: UrgFaults).
        const std::size_t seri = scratch_.find("SERI:");
        const std::size_t eol = seri == std::string::npos ? seri : scratch_.find('\n', seri);
        if (eol != std::string::npos)
          scratch_.insert(eol + 1, std::string(kVvExtraLine) + "\n");
      }
      emit(scratch_);
      return;
    }
    case Command::kII: {
      UrgStateText text;
      text.laser_on = laser_on_;
      if (motor_speed_ != 0) text.motor_speed = "Level " + std::to_string(motor_speed_);
      if (bit_rate_ != kUrg04lxDefaultBitRate) text.bit_rate = std::to_string(bit_rate_) + "[bps]";
      text.measurement_mode = streaming_ ? "Measuring" : "IDLE";  // wording unverified
      // TIME: 6 hex-looking digits in the WIKI example (A5, encoding unverified): hex ms.
      char t[8];
      std::snprintf(t, sizeof t, "%06X", static_cast<unsigned>(timer_ms(now)));
      text.time = t;
      if (hw != 0) text.status = "Hardware trouble " + std::to_string(hw) + ".";
      append_ii_reply(scratch_, line, config_.identity, text);
      emit(scratch_);
      return;
    }
    case Command::kScip20:
    case Command::kUnknown:
      // SCIP2.0 is not a command in 2.0 mode (A5; exact code unverified: 0E).
      st = kStatusUndefined;
      break;
  }
  append_simple_reply(scratch_, line, st);
  emit(scratch_);
}

void UrgModel::handle_scan_request(std::string_view line, const Request& r, Nanos now) {
  const int hw = faults_.hardware_error_status;
  if (is_hardware_code(hw)) {
    append_simple_reply(scratch_, line, status_of_number(hw));
    emit(scratch_);
    return;
  }
  append_simple_reply(scratch_, line, kStatusOk);  // the ack comes at once (A7, A10)
  emit(scratch_);
  // A new MD/MS replaces a running one; the laser switches on by itself (A5).
  streaming_ = true;
  laser_on_ = true;
  stream_request_ = r;
  stream_echo_ = std::string(line);
  unlimited_ = r.scan.count == 0;
  remaining_ = r.scan.count;
  next_scan_start_ = revolution_start_at_or_after(now);
}

}  // namespace eyecontact::scip
