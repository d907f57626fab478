#pragma once
// UrgModel: a deterministic model of a Hokuyo URG-04LX speaking SCIP 2.0 — the core of the laser
// emulator (docs/protocols.md A10). Sans-IO and clock-free: the owner passes host bytes and the
// current time in, advances time, and takes the sensor's output bytes out. One thread at a time.
//
// Time model: the mirror turns continuously, one revolution per kUrg04lxScanPeriod since boot;
// revolution k passes step 0 at boot + k·period (that instant is the scan's timestamp, A7) and
// its block is sent when the revolution completes. Faults are drawn from a seeded
// std::mt19937_64, so a run is reproducible per seed.

#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/scip/reply_encoder.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/status.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace eyecontact::scip {

// What the laser sees. fill() gets one slot per step 0..768 (kUrg04lxStepCount) and the time the
// revolution passed step 0; it writes ranges in mm (values < 20 are error codes, A8).
class RangeSource {
 public:
  virtual ~RangeSource() = default;
  virtual void fill(std::span<std::uint16_t> ranges_by_step, Nanos scan_start) = 0;
};

// The same range everywhere (a round room), or a function of (step, time) for tests.
class ConstantRange final : public RangeSource {
 public:
  explicit ConstantRange(std::uint16_t range_mm) : range_mm_(range_mm) {}
  void fill(std::span<std::uint16_t> ranges_by_step, Nanos scan_start) override;

 private:
  std::uint16_t range_mm_;
};
class FunctionRange final : public RangeSource {
 public:
  using Fn = std::function<std::uint16_t(int step, Nanos scan_start)>;
  explicit FunctionRange(Fn fn) : fn_(std::move(fn)) {}
  void fill(std::span<std::uint16_t> ranges_by_step, Nanos scan_start) override;

 private:
  Fn fn_;
};

// Fault injection (A10). Probabilities are per opportunity; 0 disables a knob.
struct UrgFaults {
  double bad_data_sum_probability = 0.0;  // per data line of a scan reply (GD/GS/MD/MS)
  // Every Nth scan reply — GD/GS and MD/MS blocks alike, counted together — gets a wrong sum on
  // its first data line (0 = off).
  int bad_scan_sum_every_nth = 0;
  double drop_byte_probability = 0.0;     // per output byte
  double garbage_probability = 0.0;       // per reply: a line of printable noise before it
  int garbage_max_chars = 40;             // noise line length 1..max (> 128 makes overlong lines)
  double truncate_probability = 0.0;      // per scan block: data cut short, then LF LF
  bool wrong_serial_sum = false;          // VV SERI line with a wrong sum (urg_c PR #4, Part C)
  // A firmware quirk reported against urg_c: the VV reply carries one line more than its five
  // fields. Which bytes that line holds is not on record (docs/protocols.md, after A10); the
  // model's choice is kVvExtraLine after the SERI line — no `LABEL:value;` field, no valid sum —
  // so a host that counts VV's lines, or insists on their sums, trips over it.
  bool vv_extra_line = false;
  int hardware_error_status = 0;          // 50..97: scans/BM/GD answer with it (0 = healthy)
  bool silent = false;                    // stop answering: input ignored, nothing output
};

// The line the vv_extra_line quirk adds (model choice: see UrgFaults).
inline constexpr std::string_view kVvExtraLine = "EXTRA";

struct UrgModelConfig {
  bool boot_in_scip2 = false;  // the URG-04LX boots in SCIP 1.1 unless reconfigured (A5)
  std::uint32_t boot_timer_ms = 0;  // timer value at boot (tests use it to exercise the wrap)
  Nanos boot_time{0};               // `now` at power-up
  std::uint64_t seed = 1;
  UrgIdentity identity;
};

class UrgModel {
 public:
  struct Stats {
    std::uint64_t requests = 0;        // non-empty request lines
    std::uint64_t scan_blocks = 0;     // MD/MS blocks emitted (incl. faulty ones)
    std::uint64_t scan_replies = 0;    // replies with ranges: GD/GS and MD/MS blocks
    std::uint64_t overlong_requests = 0;
    // injected faults, for tests to compare with what the host detected
    std::uint64_t bad_sums_injected = 0;
    std::uint64_t bytes_dropped = 0;
    std::uint64_t garbage_lines_injected = 0;
    std::uint64_t blocks_truncated = 0;
    std::uint64_t silent_bytes_suppressed = 0;
  };

  UrgModel(UrgModelConfig config, RangeSource& scene);

  // Host bytes arriving at `now`. Scans due before `now` are emitted first, so the output order
  // is what a host would see on the wire.
  void receive(std::span<const char> bytes, Nanos now);
  void receive(std::string_view bytes, Nanos now) { receive(std::span<const char>(bytes), now); }
  // Emits the MD/MS blocks whose revolution completed by `now`.
  void advance(Nanos now);
  // The sensor's output so far (and clears it).
  std::string take_output();

  UrgFaults& faults() { return faults_; }
  const Stats& stats() const { return stats_; }

  // Introspection for tests and the emulator's status display.
  bool scip2() const { return scip2_; }
  bool laser_on() const { return laser_on_; }
  bool time_adjust_mode() const { return tm_mode_; }
  bool streaming() const { return streaming_; }
  std::uint32_t bit_rate() const { return bit_rate_; }
  int motor_speed() const { return motor_speed_; }
  int sensitivity() const { return sensitivity_; }
  // The 24-bit sensor timer at `now` (A7: wraps every 2^24 ms; RS resets it).
  std::uint32_t timer_ms(Nanos now) const;

 private:
  void handle_line(std::string_view line, Nanos now);
  void handle_scip2(std::string_view line, const ParsedRequest& p, Nanos now);
  void handle_scan_request(std::string_view line, const Request& r, Nanos now);
  void emit_scan_block(Nanos scan_start);
  // The bad-sum faults on the scan reply in scratch_ (echo, status, timestamp, data lines, empty
  // line); returns where its data lines begin and end.
  std::pair<std::size_t, std::size_t> apply_sum_faults();
  void stop_streaming();
  Nanos revolution_start_at_or_after(Nanos t) const;
  // Appends one reply to the output, applying garbage / dropped-byte / silence faults.
  void emit(std::string_view reply);
  bool chance(double p);

  UrgModelConfig config_;
  RangeSource& scene_;
  UrgFaults faults_;
  Stats stats_;
  std::mt19937_64 rng_;
  RequestFramer framer_;

  bool scip2_ = false;
  bool laser_on_ = false;
  bool tm_mode_ = false;
  std::uint32_t bit_rate_ = kUrg04lxDefaultBitRate;
  int motor_speed_ = 0;  // CR level, 0 = default
  int sensitivity_ = 0;  // HS
  Nanos timer_origin_{0};
  std::uint32_t timer_at_origin_ms_ = 0;

  // MD/MS streaming
  bool streaming_ = false;
  Request stream_request_;
  std::string stream_echo_;
  int remaining_ = 0;  // scans still to send; 0 with unlimited_ = true means "until QT"
  bool unlimited_ = false;
  Nanos next_scan_start_{0};

  std::uint64_t scan_replies_ = 0;  // GD/GS and MD/MS replies with ranges, for the every-Nth sum
  std::vector<std::uint16_t> ranges_by_step_;
  std::vector<std::uint16_t> values_;
  std::string scratch_;
  std::string output_;
};

}  // namespace eyecontact::scip
