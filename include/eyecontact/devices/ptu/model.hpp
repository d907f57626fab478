#pragma once
// PtuModel: a deterministic PTU-D46 (the emulator's core). Bytes in, bytes out, time passed in
// by the caller: no I/O, no threads, no clock reads, a seeded RNG for the probabilistic faults.
// The pty emulator and the lockstep simulation wrap it; tests drive it directly.
//
// Behaviour follows docs/protocols.md Part B (B9 checklist); where the manual is silent the choice is
// ours and marked "model choice" in model.cpp so a capture from real hardware can overrule it.
//
// Threading: none (one owner). Allocation: receive/advance may grow the output string (capped at
// Params::max_output_bytes) and the pending-input queue (capped at max_pending_input_bytes).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/ptu/device_codec.hpp"
#include "eyecontact/devices/ptu/motion.hpp"
#include "eyecontact/devices/ptu/protocol.hpp"

namespace eyecontact::ptu {

struct AxisParams {
  double resolution_arcsec_per_pos = kD46ResolutionArcsecPerPos;
  std::int32_t min_pos = kD46PanMinPos;  // PN/TN "found at reset" (D46-16)
  std::int32_t max_pos = kD46PanMaxPos;  // PX/TX
  // Where the mechanical stop sits beyond the soft limit; only reachable after LD. Model
  // choice: the manual gives no figure.
  std::int32_t hard_stop_margin_pos = 30;
  std::int32_t upper_speed_pos_s = kD46UpperSpeedPosS;  // PU
  std::int32_t lower_speed_pos_s = kD46LowerSpeedPosS;  // PL
  std::int32_t base_speed_pos_s = kD46BaseSpeedPosS;    // PB
  std::int32_t accel_pos_s2 = kD46AccelPosS2;           // PA
  std::int32_t speed_pos_s = kD46BaseSpeedPosS;         // PS factory value (model choice)
  std::int32_t speed_ceiling_pos_s = kD46UpperSpeedPosS;  // PU cannot be raised above this
};

inline AxisParams d46_tilt_params() {
  AxisParams p;
  p.min_pos = kD46TiltMinPos;
  p.max_pos = kD46TiltMaxPos;
  return p;
}

// A PTU-D46-17 axis in a step mode (protocol.hpp StepMode): the manual's example unit in half
// step; in full step twice the angle per position and half the positions to each limit. Model
// choice: the bounds in positions/s (PU, PL, PB) and PA in positions/s² keep their factory values
// in either mode.
AxisParams d46_17_axis(Axis axis, StepMode mode);

struct Params {
  AxisParams pan{};
  AxisParams tilt = d46_tilt_params();
  // `R` re-homes both axes; no replies until it prints `!T!T!P!P*` (B3, B7). FLIR's driver
  // waits up to 30 s; 10 s is a model choice.
  Nanos reset_duration = std::chrono::seconds(10);
  // Power-up calibration: no replies for this long (B7, Part C #11). 0 = ready at power-on.
  //
  // Input while homing (power-up calibration or `R`) — the manual only says the unit does not
  // answer (B7); what follows is the model's choice, pinned by test_ptu_model's
  // InputDuringHomingIsDiscardedNeverQueued: every byte that arrives is dropped as it comes
  // (ModelStats::bytes_ignored) — not echoed, not answered, not queued to run afterwards; the
  // rest of the line that held `R`, input queued behind `A`, and a half-typed command are
  // dropped when homing starts, and the tokenizer starts afresh when it ends (so the tail of a
  // command cut by the end of homing is read as a command of its own). With
  // Faults::startup_busy, power-up calibration instead answers each whole command with
  // `! Busy: initializing` (still running none of them).
  Nanos power_up_homing = Nanos{0};
  // FLIR v3 style banner at power-on (B7, the INDI driver): the lines, then `Initializing...` whose `*`
  // arrives when calibration ends.
  bool power_up_banner = false;
  std::vector<std::string> banner_lines{"", "", "### PAN-TILT CONTROLLER",
                                        std::string(kD46VersionText)};
  // Factory state appears to be echo ON + verbose (B3, inference).
  bool factory_echo = true;
  Feedback factory_feedback = Feedback::kVerbose;
  std::string version_text{kD46VersionText};
  std::size_t max_output_bytes = 64 * 1024;
  std::size_t max_pending_input_bytes = 4096;
};

// Field problems to reproduce (B9, Part C #11–13). All off by default; change them at any time
// through PtuModel::faults().
struct Faults {
  std::uint64_t seed = 1;
  // Probability per reply of a text line before it (flir_ptu #22).
  double garbage_line_probability = 0.0;
  std::string garbage_line{"independent (default) speed control mode"};
  // Probability per output byte that it never reaches the host.
  double drop_byte_probability = 0.0;
  // The unit stops answering: input is discarded and nothing is sent (flir_ptu #14, #20).
  bool silent = false;
  // During power-up calibration, answer every command with `! Busy: initializing` instead of
  // staying quiet ("no/odd answers", B7). Model choice of wording.
  bool startup_busy = false;
  // One unsolicited text line this long after power-on (flir_ptu #22: "right after connecting").
  std::optional<Nanos> unsolicited_after;
  std::string unsolicited_line{"independent (default) speed control mode"};
};

struct ModelStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_ignored = 0;         // arrived while homing or silent
  std::uint64_t input_overflow_bytes = 0;  // pending input over its cap
  std::uint64_t commands = 0;
  std::uint64_t errors_sent = 0;
  std::uint64_t bytes_dropped = 0;         // drop fault
  std::uint64_t output_overflow_bytes = 0; // output not taken, over its cap
  std::uint64_t garbage_lines_sent = 0;
  std::uint64_t eeprom_writes = 0;         // DS (EEPROM has limited writes, D46-25)
};

enum class ResetMode : std::uint8_t { kBoth, kPanOnly, kTiltOnly, kDisabled };

class PtuModel {
 public:
  explicit PtuModel(Params params = {}, Faults faults = {}, Nanos power_on = Nanos{0});

  // Host → unit bytes arriving at `now` (advances the model to `now` first).
  void receive(std::string_view bytes, Nanos now);
  // Runs the model up to `now`: motion, homing, blocked `A`, asynchronous messages. Time never
  // goes backwards: an earlier `now` is treated as the last one.
  void advance(Nanos now);
  // Unit → host bytes produced so far (and clears them).
  std::string take_output();

  Faults& faults() { return faults_; }
  const ModelStats& stats() const { return stats_; }
  const Params& params() const { return params_; }

  // Observers at the model's current time (the last advance).
  Nanos now() const { return now_; }
  double position_pos(Axis axis) const;
  double velocity_pos_s(Axis axis) const;
  bool moving(Axis axis) const;
  bool homing() const { return homing_; }
  bool awaiting() const { return awaiting_; }  // `A` is holding the channel
  bool echo() const { return settings_.echo; }
  Feedback feedback() const { return settings_.feedback; }
  bool limits_enabled() const { return settings_.limits_enabled; }

 private:
  struct AxisSettings {
    std::int32_t speed_pos_s = 0;  // signed in pure velocity mode
    std::int32_t upper_pos_s = 0;
    std::int32_t lower_pos_s = 0;
    std::int32_t base_pos_s = 0;
    std::int32_t accel_pos_s2 = 0;
  };
  struct Settings {  // what DS saves and DR/DF restore (D46-25)
    AxisSettings pan;
    AxisSettings tilt;
    bool echo = true;
    Feedback feedback = Feedback::kVerbose;
    bool limits_enabled = true;
    bool slaved = false;
    bool velocity_mode = false;
    ResetMode reset_mode = ResetMode::kBoth;
  };
  struct AxisState {
    AxisMotion motion;
    std::int32_t min_pos = 0;
    std::int32_t max_pos = 0;
    std::optional<std::int64_t> pending_target;  // slaved mode, executed by `A`
    std::optional<Nanos> hit_time;                // when the plan runs into a hard stop
    double hit_pos = 0.0;
  };

  Settings factory_settings() const;
  AxisState& axis(Axis a) { return a == Axis::kPan ? pan_ : tilt_; }
  const AxisState& axis(Axis a) const { return a == Axis::kPan ? pan_ : tilt_; }
  AxisSettings& axis_settings(Axis a) { return a == Axis::kPan ? settings_.pan : settings_.tilt; }
  const AxisParams& axis_params(Axis a) const { return a == Axis::kPan ? params_.pan : params_.tilt; }
  MotionLimits motion_limits(Axis a) const;
  double hard_lo(Axis a) const;
  double hard_hi(Axis a) const;

  void pump();
  void handle_byte(char c);
  void execute(const DeviceCommand& cmd);
  void execute_axis(const DeviceCommand& cmd, Axis a);
  void set_position(Axis a, std::int64_t target);
  void set_speed(Axis a, std::int64_t speed);
  void start_move(Axis a, double target);
  void halt(Axis a);
  void refresh_hit(Axis a);
  void start_homing(Nanos duration, bool power_up);
  void finish_homing();
  void apply_settings(const Settings& s);

  void reply_ok();
  void reply_error(std::string_view message);
  void reply_line(std::string_view line_with_end);  // garbage fault, then emit
  void emit(std::string_view bytes);                // drop fault, silence, cap
  double uniform01();

  Params params_;
  Faults faults_;
  std::mt19937_64 rng_;
  ModelStats stats_;
  Settings settings_;
  Settings saved_;
  AxisState pan_;
  AxisState tilt_;
  CommandTokenizer tokenizer_;
  std::deque<char> pending_in_;
  std::string out_;
  std::string scratch_;
  Nanos power_on_;
  Nanos now_;
  bool homing_ = false;
  bool power_up_homing_ = false;
  Nanos homing_end_{0};
  bool awaiting_ = false;
  bool unsolicited_sent_ = false;
  bool last_in_was_cr_ = false;
};

}  // namespace eyecontact::ptu
