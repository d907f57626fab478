#pragma once
// Host side of SCIP 2.0 replies (docs/protocols.md A2, A6, A7): a streaming, bounded, allocation-free
// parser that turns arbitrary byte chunks into complete replies, and decoders for what they carry.
//
// Errors are values: a bad sum, a malformed status, an overlong line or text that belongs to no
// reply is counted in ReplyParser::Stats and never throws. The parser only ever holds one reply
// (≤ kMaxReplyBytes); views it hands out stay valid until the next feed()/reset().

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "eyecontact/core/observations.hpp"
#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/status.hpp"

namespace eyecontact::scip {

// SCIP data lines are 64 payload chars + sum (A7); the longest URG-04LX info line is ~50 chars.
// hokuyo_node gives up after 100 bytes without LF (A1); we allow a little more.
inline constexpr std::size_t kMaxReplyLineBytes = 128;
// A full 769-step MD block: echo + status + timestamp + 37 data lines ≈ 2.4 kB (A7).
inline constexpr std::size_t kMaxReplyBytes = 4096;
inline constexpr std::size_t kMaxReplyLines = 48;  // data lines after the status line

// One data line of a reply: the payload without its sum character.
struct ReplyLine {
  std::string_view payload;
  bool sum_ok = false;
};

class Reply {
 public:
  std::string_view echo() const { return echo_; }
  Command command() const { return command_of(echo_); }
  const Status& status() const { return status_; }
  // The status line's own sum was right (always true for 1-char statuses, which have none).
  bool status_sum_ok() const { return status_sum_ok_; }
  std::size_t line_count() const { return count_; }
  ReplyLine line(std::size_t i) const { return lines_[i]; }
  std::size_t bad_sum_lines() const { return bad_sums_; }
  // VV/II lines whose sum failed: tolerated (A2: the URG-04LX SERI sum may be wrong; docs/protocols.md Part C).
  std::size_t sum_warnings() const { return warnings_; }
  // Every sum that must hold held. Status codes are for the caller to judge (status()).
  bool intact() const { return status_sum_ok_ && bad_sums_ == 0; }

 private:
  friend class ReplyParser;
  std::string_view echo_;
  Status status_;
  bool status_sum_ok_ = false;
  std::array<ReplyLine, kMaxReplyLines> lines_{};
  std::size_t count_ = 0;
  std::size_t bad_sums_ = 0;
  std::size_t warnings_ = 0;
};

class ReplyParser {
 public:
  struct Stats {
    std::uint64_t replies = 0;          // complete replies delivered
    std::uint64_t bad_sum = 0;          // data lines whose sum failed (errors)
    std::uint64_t sum_warnings = 0;     // VV/II lines whose sum failed (tolerated, A2)
    std::uint64_t bad_status = 0;       // status line malformed, missing or with a wrong sum
    std::uint64_t overlong_lines = 0;   // > kMaxReplyLineBytes without LF
    std::uint64_t overlong_replies = 0; // > kMaxReplyLines lines or kMaxReplyBytes bytes
    std::uint64_t garbage_lines = 0;    // lines that belong to no reply (no plausible echo)
    std::uint64_t stray_empty_lines = 0;  // empty lines between replies
    std::uint64_t discarded_bytes = 0;  // bytes dropped while resynchronising
    std::uint64_t hardware_errors = 0;  // delivered replies with a 50..97 status (A3)
    std::uint64_t errors() const {
      return bad_sum + bad_status + overlong_lines + overlong_replies + garbage_lines;
    }
  };

  ReplyParser() = default;
  ReplyParser(const ReplyParser&) = delete;
  ReplyParser& operator=(const ReplyParser&) = delete;

  // Consumes bytes up to and including the end of the next complete reply (or all of them) and
  // returns how many it consumed. When a reply completed, has_reply() is true and reply() holds
  // it until the next feed()/reset(). Never allocates, never throws.
  std::size_t feed(std::span<const char> bytes) noexcept;
  bool has_reply() const { return has_reply_; }
  const Reply& reply() const { return reply_; }

  // Feeds everything, calling on_reply(const Reply&) for each complete reply.
  template <class F>
  void feed_all(std::span<const char> bytes, F&& on_reply) {
    while (!bytes.empty()) {
      bytes = bytes.subspan(feed(bytes));
      if (has_reply_) on_reply(reply_);
    }
  }

  // Forget any partial reply (e.g. after reopening the port). Stats are kept.
  void reset() noexcept;
  const Stats& stats() const { return stats_; }

 private:
  enum class State : std::uint8_t { kEcho, kStatus, kData, kDiscard };
  void on_line(std::size_t begin, std::size_t len) noexcept;
  void start_discard(bool skip_rest_of_line) noexcept;
  void begin_reply() noexcept;

  std::array<char, kMaxReplyBytes> buf_{};
  std::size_t used_ = 0;        // bytes of the current reply stored (complete lines)
  std::size_t line_begin_ = 0;  // where the line being assembled starts in buf_
  std::size_t line_len_ = 0;
  bool skip_line_ = false;  // inside an overlong line: drop until LF
  State state_ = State::kEcho;
  bool info_lines_ = false;  // VV/PP/II: sums exclude the ';' (A2)
  bool warn_only_ = false;   // VV/II: sum failures are warnings (A2, docs/protocols.md Part C)
  bool has_reply_ = false;
  Reply reply_;
  Stats stats_;
};

// ----- decoders -----------------------------------------------------------------------------

enum class DecodeError {
  kNone,
  kNotAScan,         // not an MD/MS/GD/GS reply, or an acknowledgement without data
  kBadEcho,          // the echo's scan fields do not parse
  kBadStatus,        // status not 99 (MD/MS block) / 00 (GD/GS)
  kNotIntact,        // a sum failed
  kBadTimestamp,     // timestamp line missing or not 4 encoded chars
  kBadCharacter,     // a data character outside '0'..'o'
  kLengthMismatch,   // data length != value count × width
  kTooManySteps,     // more steps than a LaserScan holds
};
std::string_view to_string(DecodeError e);

struct ScanInfo {
  ScanEcho echo;           // command, fields (count = remaining scans for MD/MS blocks), tag
  int value_count = 0;     // values on the wire (before expanding clusters)
};

// Decodes an MD/MS per-scan block (status 99) or a GD/GS reply (status 00) into `out`:
// sensor_ms, first_step = start, and one range per STEP: with cluster > 1 each value is repeated
// for the steps it covers, so ranges_mm keeps LaserScan's "one range per step" meaning and
// count = end − start + 1. Data lines are treated as one joined string: values straddle the
// 64-char line boundaries (A7). stamp and seq are left to the caller (the driver maps the sensor
// clock to the host). No allocation. On error `out` is unspecified.
DecodeError decode_scan(const Reply& reply, LaserScan& out, ScanInfo* info = nullptr) noexcept;

// The remaining-scans field of an MD/MS block echo (A7: nn−1 … 00; 00 for unlimited streams).
std::optional<int> remaining_scans(std::string_view echo);

// The "LABEL:value" lines of VV/PP/II (A6): the text between "LABEL:" and the final ';'.
std::optional<std::string_view> find_field(const Reply& reply, std::string_view label);

struct VersionInfo {  // VV
  std::string vendor, product, firmware, protocol, serial;
};
struct SensorParams {  // PP
  std::string model;
  int dmin_mm = 0, dmax_mm = 0, ares = 0, amin = 0, amax = 0, afrt = 0, scan_rpm = 0;
};
struct SensorState {  // II
  std::string model, laser, motor_speed, measurement_mode, bit_rate, time, status;
  bool laser_on() const { return laser == "ON"; }
};
// nullopt when the reply is not the right command, its status is not 00, a required field is
// missing or (PP) a sum failed. VV/II tolerate sum warnings (A2).
std::optional<VersionInfo> decode_vv(const Reply& reply);
std::optional<SensorParams> decode_pp(const Reply& reply);
std::optional<SensorState> decode_ii(const Reply& reply);
// TM1: the sensor time in ms, from the 4-char line after the status (A5).
std::optional<std::uint32_t> decode_tm1(const Reply& reply);

}  // namespace eyecontact::scip
