#include "eyecontact/devices/ptu/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eyecontact::ptu {
namespace {

constexpr std::string_view kInitializingText = "Initializing...";  // FLIR v3 banner (B7, the INDI driver)

std::int64_t round_pos(double p) { return std::llround(p); }

std::int32_t clamp_i32(std::int64_t v) {
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(
      v, std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()));
}

}  // namespace

AxisParams d46_17_axis(Axis axis, StepMode mode) {
  AxisParams p = axis == Axis::kPan ? AxisParams{} : d46_tilt_params();
  if (mode == StepMode::kFull) {
    p.resolution_arcsec_per_pos = kD46FullStepResolutionArcsecPerPos;
    // Half the positions to the same stops (truncated toward zero: inside the half-step limit).
    p.min_pos /= 2;
    p.max_pos /= 2;
    p.hard_stop_margin_pos /= 2;
  }
  return p;
}

PtuModel::PtuModel(Params params, Faults faults, Nanos power_on)
    : params_(std::move(params)),
      faults_(std::move(faults)),
      rng_(faults_.seed),
      power_on_(power_on),
      now_(power_on) {
  settings_ = factory_settings();
  saved_ = settings_;
  pan_.min_pos = params_.pan.min_pos;
  pan_.max_pos = params_.pan.max_pos;
  tilt_.min_pos = params_.tilt.min_pos;
  tilt_.max_pos = params_.tilt.max_pos;
  pan_.motion.stop_at(0.0, now_);
  tilt_.motion.stop_at(0.0, now_);
  if (params_.power_up_banner) {
    for (const auto& line : params_.banner_lines) {
      emit(line);
      emit(kLineEnd);
    }
    emit(kInitializingText);  // its `*` follows when calibration ends
  }
  if (params_.power_up_homing > Nanos{0}) {
    start_homing(params_.power_up_homing, true);
  } else if (params_.power_up_banner) {
    emit("*");
    emit(kLineEnd);
  }
}

PtuModel::Settings PtuModel::factory_settings() const {
  Settings s;
  const auto from = [](const AxisParams& p) {
    return AxisSettings{p.speed_pos_s, p.upper_speed_pos_s, p.lower_speed_pos_s,
                        p.base_speed_pos_s, p.accel_pos_s2};
  };
  s.pan = from(params_.pan);
  s.tilt = from(params_.tilt);
  s.echo = params_.factory_echo;
  s.feedback = params_.factory_feedback;
  return s;
}

MotionLimits PtuModel::motion_limits(Axis a) const {
  const AxisSettings& s = a == Axis::kPan ? settings_.pan : settings_.tilt;
  MotionLimits m;
  m.speed_pos_s = std::max(1.0, std::abs(static_cast<double>(s.speed_pos_s)));
  m.base_pos_s = static_cast<double>(s.base_pos_s);
  m.accel_pos_s2 = std::max(1.0, static_cast<double>(s.accel_pos_s2));
  return m;
}

double PtuModel::hard_lo(Axis a) const {
  return static_cast<double>(axis(a).min_pos) - axis_params(a).hard_stop_margin_pos;
}
double PtuModel::hard_hi(Axis a) const {
  return static_cast<double>(axis(a).max_pos) + axis_params(a).hard_stop_margin_pos;
}

double PtuModel::position_pos(Axis a) const { return axis(a).motion.position_at(now_); }
double PtuModel::velocity_pos_s(Axis a) const { return axis(a).motion.velocity_at(now_); }
bool PtuModel::moving(Axis a) const { return axis(a).motion.moving_at(now_); }

std::string PtuModel::take_output() {
  std::string s;
  s.swap(out_);
  return s;
}

// ---- Time -----------------------------------------------------------------------------------------

void PtuModel::advance(Nanos now) {
  now = std::max(now, now_);
  constexpr Nanos kNever = Nanos::max();
  while (true) {
    // The earliest pending event at or before `now`; events at one instant run in a fixed
    // order (hard stops, then `A`, homing, unsolicited text) so the output is deterministic.
    Nanos next = kNever;
    for (const Axis a : {Axis::kPan, Axis::kTilt}) {
      if (axis(a).hit_time) next = std::min(next, *axis(a).hit_time);
    }
    if (awaiting_) {
      next = std::min(next, std::max(pan_.motion.end_time(), tilt_.motion.end_time()));
    }
    if (homing_) next = std::min(next, homing_end_);
    if (faults_.unsolicited_after && !unsolicited_sent_) {
      next = std::min(next, power_on_ + *faults_.unsolicited_after);
    }
    if (next > now) break;
    now_ = std::max(now_, next);
    bool progressed = false;

    for (const Axis a : {Axis::kPan, Axis::kTilt}) {
      AxisState& ax = axis(a);
      if (ax.hit_time && *ax.hit_time <= now_) {
        // Ran into the mechanical stop with soft limits off: stop dead, report `!P`/`!T` with
        // no line end (B3, B9). Position is now out of synchrony until the next reset (B7).
        ax.motion.stop_at(ax.hit_pos, now_);
        ax.hit_time.reset();
        progressed = true;
        emit(a == Axis::kPan ? "!P" : "!T");
      }
    }
    if (awaiting_ && !pan_.motion.moving_at(now_) && !tilt_.motion.moving_at(now_)) {
      awaiting_ = false;
      progressed = true;
      reply_ok();  // B6: `A` answers `*` only when motion has ended
    }
    if (homing_ && homing_end_ <= now_) {
      finish_homing();
      progressed = true;
    }
    if (faults_.unsolicited_after && !unsolicited_sent_ &&
        power_on_ + *faults_.unsolicited_after <= now_) {
      unsolicited_sent_ = true;
      progressed = true;
      emit(faults_.unsolicited_line);
      emit(kLineEnd);
    }
    pump();  // input held behind `A` or the reset runs at the instant it is released
    // Every event clears itself; should one ever not, stop rather than spin (a hung emulator
    // is worse than a late reply).
    if (!progressed) break;
  }
  now_ = now;
}

// ---- Input ----------------------------------------------------------------------------------------

void PtuModel::receive(std::string_view bytes, Nanos now) {
  advance(now);
  stats_.bytes_received += bytes.size();
  for (const char c : bytes) {
    if (faults_.silent) {
      ++stats_.bytes_ignored;
      continue;
    }
    if (homing_) {
      // A unit calibrating does not listen (B7). With startup_busy it answers oddly instead.
      if (power_up_homing_ && faults_.startup_busy) {
        if (tokenizer_.push(c)) reply_error(kBusyMessage);
      } else {
        ++stats_.bytes_ignored;
      }
      continue;
    }
    if (pending_in_.size() >= params_.max_pending_input_bytes) {
      ++stats_.input_overflow_bytes;
      continue;
    }
    pending_in_.push_back(c);
    pump();
  }
}

void PtuModel::pump() {
  while (!awaiting_ && !homing_ && !pending_in_.empty()) {
    const char c = pending_in_.front();
    pending_in_.pop_front();
    handle_byte(c);
  }
}

void PtuModel::handle_byte(char c) {
  if (settings_.echo) {
    // B3: every received character is re-sent, the delimiter too; a CR comes back as CR LF.
    // Model choice: the LF of a CR LF pair is not echoed again (the INDI driver's captures show one line
    // end per command sent with CR LF).
    if (c == '\r') {
      emit(kLineEnd);
    } else if (c == '\n') {
      if (!last_in_was_cr_) emit(kLineEnd);
    } else {
      emit(std::string_view(&c, 1));
    }
  }
  last_in_was_cr_ = c == '\r';
  if (const auto cmd = tokenizer_.push(c)) execute(*cmd);
}

// ---- Commands -------------------------------------------------------------------------------------

void PtuModel::execute(const DeviceCommand& cmd) {
  ++stats_.commands;
  if (cmd.status == TokenStatus::kUnknownCommand) {
    reply_error(kIllegalCommandMessage);
    return;
  }
  if (cmd.status == TokenStatus::kBadArgument) {
    reply_error(kIllegalArgumentMessage);
    return;
  }
  if (const auto a = op_axis(cmd.op)) {
    execute_axis(cmd, *a);
    return;
  }
  const Feedback fb = settings_.feedback;
  switch (cmd.op) {
    case Op::kLimitQuery:
      format_text(scratch_.assign(""), settings_.limits_enabled
                                           ? (fb == Feedback::kVerbose
                                                  ? "Limit bounds are ENABLED (soft limits enabled)"
                                                  : "ENABLED")
                                           : (fb == Feedback::kVerbose
                                                  ? "Limit bounds are DISABLED (soft limits disabled)"
                                                  : "DISABLED"));
      reply_line(scratch_);
      return;
    case Op::kLimitEnable:
    case Op::kLimitDisable:
      settings_.limits_enabled = cmd.op == Op::kLimitEnable;
      reply_ok();
      return;
    case Op::kControlQuery:
      // Wording is a model choice; compare flir_ptu #22's "independent (default) speed control
      // mode".
      format_text(scratch_.assign(""), settings_.velocity_mode ? "Pure velocity control mode"
                                                               : "Independent speed control mode");
      reply_line(scratch_);
      return;
    case Op::kControlIndependent:
    case Op::kControlVelocity: {
      const bool velocity = cmd.op == Op::kControlVelocity;
      if (velocity != settings_.velocity_mode) {
        // Model choice: switching modes stops both axes. Entering CV the speed is 0 (nothing
        // moves until PS); leaving it the desired speed is the factory one again.
        halt(Axis::kPan);
        halt(Axis::kTilt);
        settings_.pan.speed_pos_s = velocity ? 0 : params_.pan.speed_pos_s;
        settings_.tilt.speed_pos_s = velocity ? 0 : params_.tilt.speed_pos_s;
      }
      settings_.velocity_mode = velocity;
      reply_ok();
      return;
    }
    case Op::kImmediate:
      settings_.slaved = false;
      pan_.pending_target.reset();
      tilt_.pending_target.reset();
      reply_ok();
      return;
    case Op::kSlaved:
      settings_.slaved = true;
      reply_ok();
      return;
    case Op::kAwait:
      // B6: in slaved mode `A` starts the stored targets together; in either mode it holds the
      // channel until both axes stop (input queues behind it, advance() releases it).
      for (const Axis a : {Axis::kPan, Axis::kTilt}) {
        AxisState& ax = axis(a);
        if (ax.pending_target) {
          start_move(a, static_cast<double>(*ax.pending_target));
          ax.pending_target.reset();
        }
      }
      if (pan_.motion.moving_at(now_) || tilt_.motion.moving_at(now_)) {
        awaiting_ = true;
      } else {
        reply_ok();
      }
      return;
    case Op::kHalt:
      halt(Axis::kPan);
      halt(Axis::kTilt);
      reply_ok();
      return;
    case Op::kReset:
      if (settings_.reset_mode == ResetMode::kDisabled) {
        reply_ok();  // model choice for RD (the manuals and drivers disagree)
        return;
      }
      start_homing(params_.reset_duration, false);
      return;
    case Op::kResetModeEnable:
    case Op::kResetModeDisable:
    case Op::kResetModePan:
    case Op::kResetModeTilt:
      // D46 reading of B7: mode selectors answered `*`, applied at the next reset.
      settings_.reset_mode = cmd.op == Op::kResetModeEnable    ? ResetMode::kBoth
                             : cmd.op == Op::kResetModeDisable ? ResetMode::kDisabled
                             : cmd.op == Op::kResetModePan     ? ResetMode::kPanOnly
                                                               : ResetMode::kTiltOnly;
      reply_ok();
      return;
    case Op::kEchoQuery:
      format_text(scratch_.assign(""), settings_.echo ? "Echoing ON" : "Echoing OFF");  // [HM]
      reply_line(scratch_);
      return;
    case Op::kEchoEnable:
    case Op::kEchoDisable:
      settings_.echo = cmd.op == Op::kEchoEnable;
      reply_ok();
      return;
    case Op::kFeedbackQuery:
      format_text(scratch_.assign(""), fb == Feedback::kTerse ? "ASCII terse mode"
                                                              : "ASCII verbose mode");  // B3
      reply_line(scratch_);
      return;
    case Op::kTerse:
    case Op::kVerbose:
      settings_.feedback = cmd.op == Op::kTerse ? Feedback::kTerse : Feedback::kVerbose;
      reply_ok();
      return;
    case Op::kVersion:
      format_text(scratch_.assign(""), params_.version_text);
      reply_line(scratch_);
      return;
    case Op::kVoltage:
      format_text(scratch_.assign(""), kD46VoltageText);
      reply_line(scratch_);
      return;
    case Op::kSaveDefaults:
      saved_ = settings_;
      ++stats_.eeprom_writes;
      reply_ok();
      return;
    case Op::kRestoreDefaults:
      apply_settings(saved_);
      reply_ok();
      return;
    case Op::kFactoryDefaults:
      apply_settings(factory_settings());
      reply_ok();
      return;
    case Op::kSelectUnit:
      // Model choice: a single unit on a point-to-point link; selection is accepted silently.
      return;
    case Op::kHostBaud:
      reply_ok();  // a pty has no baud rate; accepting it is all the emulator can do
      return;
    default:
      reply_error(kIllegalCommandMessage);
      return;
  }
}

void PtuModel::execute_axis(const DeviceCommand& cmd, Axis a) {
  AxisState& ax = axis(a);
  AxisSettings& s = axis_settings(a);
  const Feedback fb = settings_.feedback;
  const Op pan_form = a == Axis::kPan ? cmd.op : [&] {
    for (const Op p : {Op::kPanPosition, Op::kPanOffset, Op::kPanResolution, Op::kPanMin,
                       Op::kPanMax, Op::kPanSpeed, Op::kPanUpperSpeed, Op::kPanLowerSpeed,
                       Op::kPanAccel, Op::kPanBaseSpeed, Op::kPanDeltaSpeed, Op::kHaltPan}) {
      if (axis_op(p, Axis::kTilt) == cmd.op) return p;
    }
    return cmd.op;
  }();
  const auto answer = [&](std::int64_t v) {
    format_value(scratch_.assign(""), fb, cmd.op, v);
    reply_line(scratch_);
  };
  const std::int64_t pos_now = round_pos(ax.motion.position_at(now_));

  switch (pan_form) {
    case Op::kPanPosition:
      if (!cmd.value) return answer(pos_now);  // the current, possibly moving, position (B4)
      return set_position(a, *cmd.value);
    case Op::kPanOffset:
      if (!cmd.value) {
        return answer(ax.pending_target ? *ax.pending_target : round_pos(ax.motion.target()));
      }
      return set_position(a, pos_now + *cmd.value);  // "from current" (D46-15)
    case Op::kPanResolution:
      format_resolution(scratch_.assign(""), fb, a, axis_params(a).resolution_arcsec_per_pos);
      return reply_line(scratch_);
    case Op::kPanMin:
      return answer(ax.min_pos);
    case Op::kPanMax:
      return answer(ax.max_pos);
    case Op::kPanSpeed:
      if (!cmd.value) return answer(s.speed_pos_s);
      return set_speed(a, *cmd.value);
    case Op::kPanDeltaSpeed:
      if (!cmd.value) return answer(round_pos(ax.motion.velocity_at(now_)));
      return set_speed(a, static_cast<std::int64_t>(s.speed_pos_s) + *cmd.value);
    case Op::kPanUpperSpeed: {
      if (!cmd.value) return answer(s.upper_pos_s);
      const std::int32_t v = *cmd.value;
      if (v > axis_params(a).speed_ceiling_pos_s) {
        return reply_error(speed_exceeds_message(a, axis_params(a).speed_ceiling_pos_s));
      }
      if (v < s.lower_pos_s || v <= 0) return reply_error(speed_below_message(s.lower_pos_s));
      s.upper_pos_s = v;
      if (std::abs(s.speed_pos_s) > v) s.speed_pos_s = s.speed_pos_s < 0 ? -v : v;
      return reply_ok();
    }
    case Op::kPanLowerSpeed: {
      if (!cmd.value) return answer(s.lower_pos_s);
      const std::int32_t v = *cmd.value;
      if (v < 0) return reply_error(speed_below_message(0));
      if (v > s.upper_pos_s) return reply_error(speed_exceeds_message(a, s.upper_pos_s));
      s.lower_pos_s = v;
      return reply_ok();
    }
    case Op::kPanBaseSpeed: {
      if (!cmd.value) return answer(s.base_pos_s);
      const std::int32_t v = *cmd.value;
      if (v < 0) return reply_error(speed_below_message(0));
      if (v > s.upper_pos_s) return reply_error(speed_exceeds_message(a, s.upper_pos_s));
      s.base_pos_s = v;  // not on-the-fly (D46-22): used from the next move on
      return reply_ok();
    }
    case Op::kPanAccel:
      if (!cmd.value) return answer(s.accel_pos_s2);
      if (*cmd.value <= 0) return reply_error(kIllegalArgumentMessage);
      s.accel_pos_s2 = *cmd.value;  // not on-the-fly (PTU-D300 manual p. 23)
      return reply_ok();
    case Op::kHaltPan:
      halt(a);
      return reply_ok();
    default:
      return reply_error(kIllegalCommandMessage);
  }
}

void PtuModel::set_position(Axis a, std::int64_t target) {
  AxisState& ax = axis(a);
  if (settings_.limits_enabled) {
    // D46-16: refused with `!`, the command is not executed.
    if (target > ax.max_pos) return reply_error(position_limit_message(a, true, ax.max_pos));
    if (target < ax.min_pos) return reply_error(position_limit_message(a, false, ax.min_pos));
  }
  if (settings_.slaved) {
    ax.pending_target = target;  // B6: executed by the next `A`
  } else {
    start_move(a, static_cast<double>(target));  // B6: on the fly
  }
  reply_ok();
}

void PtuModel::set_speed(Axis a, std::int64_t speed) {
  AxisState& ax = axis(a);
  AxisSettings& s = axis_settings(a);
  const std::int64_t magnitude = speed < 0 ? -speed : speed;
  if (settings_.velocity_mode) {
    // B6/D46-23: in pure velocity mode the sign of PS is the direction; 0 stops.
    if (speed != 0 && magnitude < s.lower_pos_s) return reply_error(speed_below_message(s.lower_pos_s));
    if (magnitude > s.upper_pos_s) return reply_error(speed_exceeds_message(a, s.upper_pos_s));
    s.speed_pos_s = clamp_i32(speed);
    if (speed == 0) {
      halt(a);
    } else {
      // Run toward the soft limit (stopping there), or with limits off into the hard stop.
      const double bound = speed > 0 ? (settings_.limits_enabled ? ax.max_pos : hard_hi(a) + 1e6)
                                     : (settings_.limits_enabled ? ax.min_pos : hard_lo(a) - 1e6);
      start_move(a, bound);
    }
    return reply_ok();
  }
  if (speed < s.lower_pos_s) return reply_error(speed_below_message(s.lower_pos_s));
  if (speed > s.upper_pos_s) return reply_error(speed_exceeds_message(a, s.upper_pos_s));
  s.speed_pos_s = clamp_i32(speed);
  if (ax.motion.moving_at(now_)) start_move(a, ax.motion.target());  // on the fly (PTU-D300 manual p. 22)
  reply_ok();
}

void PtuModel::start_move(Axis a, double target) {
  axis(a).motion.move_to(target, motion_limits(a), now_);
  refresh_hit(a);
}

void PtuModel::halt(Axis a) {
  AxisState& ax = axis(a);
  ax.pending_target.reset();
  if (!ax.motion.moving_at(now_)) return;
  ax.motion.halt(motion_limits(a), now_);
  refresh_hit(a);
}

void PtuModel::refresh_hit(Axis a) {
  AxisState& ax = axis(a);
  const double lo = hard_lo(a);
  const double hi = hard_hi(a);
  ax.hit_time = ax.motion.exit_time(lo, hi, now_);
  if (ax.hit_time) {
    ax.hit_pos = std::clamp(ax.motion.position_at(*ax.hit_time), lo, hi);
    ax.hit_time = std::max(*ax.hit_time, now_);
  }
}

void PtuModel::start_homing(Nanos duration, bool power_up) {
  homing_ = true;
  power_up_homing_ = power_up;
  homing_end_ = now_ + duration;
  awaiting_ = false;
  // Model choice: the reset throws away whatever input was queued and any unfinished token.
  pending_in_.clear();
  tokenizer_.reset();
  for (const Axis a : {Axis::kPan, Axis::kTilt}) {
    AxisState& ax = axis(a);
    ax.pending_target.reset();
    ax.hit_time.reset();
    ax.motion.stop_at(ax.motion.position_at(now_), now_);
  }
}

void PtuModel::finish_homing() {
  homing_ = false;
  tokenizer_.reset();
  const ResetMode mode = settings_.reset_mode;
  const bool pan = power_up_homing_ || mode != ResetMode::kTiltOnly;
  const bool tilt = power_up_homing_ || mode != ResetMode::kPanOnly;
  // Limits are "determined upon unit reset" (D46-16): the homed axes find them again.
  if (pan) {
    pan_.motion.stop_at(0.0, now_);
    pan_.min_pos = params_.pan.min_pos;
    pan_.max_pos = params_.pan.max_pos;
  }
  if (tilt) {
    tilt_.motion.stop_at(0.0, now_);
    tilt_.min_pos = params_.tilt.min_pos;
    tilt_.max_pos = params_.tilt.max_pos;
  }
  if (power_up_homing_) {
    power_up_homing_ = false;
    if (params_.power_up_banner) {
      emit("*");  // completes `Initializing...*` (B7, the INDI driver)
      emit(kLineEnd);
    }
    return;
  }
  // B3: `!T!T!P!P*` for both axes; single-axis forms as FLIR v3 prints them for RT/RP (B7).
  scratch_.clear();
  if (tilt) scratch_ += "!T!T";
  if (pan) scratch_ += "!P!P";
  scratch_ += '*';
  scratch_ += kLineEnd;
  reply_line(scratch_);
}

void PtuModel::apply_settings(const Settings& s) {
  const bool velocity_changed = s.velocity_mode != settings_.velocity_mode;
  settings_ = s;
  if (velocity_changed) {
    halt(Axis::kPan);
    halt(Axis::kTilt);
  }
}

// ---- Output ---------------------------------------------------------------------------------------

void PtuModel::reply_ok() {
  scratch_.assign("*");
  scratch_ += kLineEnd;
  reply_line(scratch_);
}

void PtuModel::reply_error(std::string_view message) {
  ++stats_.errors_sent;
  std::string line;
  format_error(line, message);
  reply_line(line);
}

void PtuModel::reply_line(std::string_view line_with_end) {
  if (faults_.garbage_line_probability > 0.0 && uniform01() < faults_.garbage_line_probability) {
    ++stats_.garbage_lines_sent;
    emit(faults_.garbage_line);
    emit(kLineEnd);
  }
  emit(line_with_end);
}

void PtuModel::emit(std::string_view bytes) {
  if (faults_.silent) return;
  for (const char c : bytes) {
    if (faults_.drop_byte_probability > 0.0 && uniform01() < faults_.drop_byte_probability) {
      ++stats_.bytes_dropped;
      continue;
    }
    if (out_.size() >= params_.max_output_bytes) {
      ++stats_.output_overflow_bytes;
      continue;
    }
    out_.push_back(c);
  }
}

double PtuModel::uniform01() {
  // From the raw 64 bits, not std::uniform_real_distribution: the distributions are
  // implementation-defined, the engine is not, so a seed replays on any standard library.
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

}  // namespace eyecontact::ptu
