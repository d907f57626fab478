#pragma once
// Host side of the PTU-D46 ASCII protocol, sans I/O: command encoding and a streaming reply
// parser. The driver owns the transport (serial port, pty, capture file) and passes bytes in
// and out; nothing here reads a clock or touches a file descriptor.
//
// Threading: none. One parser per connection, used from one thread.
// Allocation: encode_* append to a caller's string; ReplyParser::feed appends Reply values
// (which own their text) to a caller's vector. The line buffer is fixed at kMaxLineBytes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/devices/ptu/protocol.hpp"

namespace eyecontact::ptu {

// ---- Encoding (B2: lower case, one space after each command, signed decimal values) --------

// Appends a command without a value ("pp ", "ft "). Programmer mistake (std::invalid_argument)
// for an op that requires a value (_n) or has its own syntax (@).
void encode_command(std::string& out, Op op);
// Appends a command with a value ("pp1500 ", "ts-20 "). Programmer mistake for an op that never
// takes a value (a query or an action).
void encode_command(std::string& out, Op op, std::int32_t value);
std::string encode_command(Op op);
std::string encode_command(Op op, std::int32_t value);

// ---- Replies ----------------------------------------------------------------------------------

enum class ReplyKind : std::uint8_t {
  kSuccess,        // `*` or `* <result>` (terse or verbose)
  kFailure,        // `! <message>`: the command was not executed
  kLimitHit,       // asynchronous `!P` / `!T`: an axis ran into a stop (B3)
  kResetComplete,  // `!T!T!P!P*` after `R` (also `!P!P*`, `!T!T*` for one axis, B7 and the INDI driver)
  kUnsolicited,    // a line that is no reply: banner, mode text, junk (Part C #13)
};

// What a `!` message complains about, from its wording (B5). Drivers act on the kind; the text
// is for the operator.
enum class DeviceError : std::uint8_t {
  kPositionLimit,   // "! Maximum allowable Pan position is 3090"
  kSpeedLimit,      // "! Pan speed cannot exceed …", "! Motor speed cannot be less than …"
  kIllegalCommand,  // unknown command
  kIllegalArgument, // bad value
  kBusy,            // the unit is initialising
  kOther,           // e.g. "! Axis Error" (the INDI driver)
};
inline constexpr std::size_t kDeviceErrorKinds = 6;

struct AxisSet {
  bool pan = false;
  bool tilt = false;
  friend bool operator==(const AxisSet&, const AxisSet&) = default;
};

struct Reply {
  ReplyKind kind = ReplyKind::kSuccess;
  // kSuccess: the first whitespace-separated numeric token of the result ("* Current Pan
  // position is -500" → -500, "* 185.1428 seconds arc per Pan position" → 185.1428, B5).
  std::optional<double> value;
  // kSuccess/kFailure: the text after `*`/`!`, trimmed. kUnsolicited: the whole line.
  std::string text;
  DeviceError error = DeviceError::kOther;  // kFailure only
  AxisSet axes;                             // kLimitHit (one axis) / kResetComplete
};

// Classifies the wording of a `!` message (text after the `!`).
DeviceError classify_error(std::string_view message);

struct ReplyCounters {
  std::uint64_t successes = 0;
  std::uint64_t failures = 0;
  std::array<std::uint64_t, kDeviceErrorKinds> failures_by_kind{};
  std::uint64_t limit_hits_pan = 0;
  std::uint64_t limit_hits_tilt = 0;
  std::uint64_t resets = 0;
  std::uint64_t echo_lines = 0;     // lines (or line prefixes) that were our own echoed commands
  std::uint64_t garbage_lines = 0;  // unsolicited/unparseable lines, including overlong ones
  std::uint64_t overlong_lines = 0; // lines longer than kMaxLineBytes, discarded
};

// Streaming parser of what the PTU sends. Feed any chunking; the events are the same as for the
// whole stream at once (every decision is made per byte). Never throws on input.
//
// Lines end LF (CR stripped) or a bare CR (B3: split on LF, strip CR; MVR ends at CR). Echoed
// commands in front of a reply are skipped (B3; the INDI driver: `PP * 100`). `!P`/`!T` at the start of a
// line are reported at once; because a lone `!T`, `!T!T`, `!T!T!P`, `!T!T!P!P` or `!P` may still
// grow into a reset reply, those are held until the next byte — call flush_pending() when the
// line goes quiet (read timeout) to get them as limit hits.
class ReplyParser {
 public:
  static constexpr std::size_t kMaxLineBytes = 256;  // V is the longest reply, ~100 bytes (B5)

  void feed(std::string_view bytes, std::vector<Reply>& out);
  std::vector<Reply> feed(std::string_view bytes);
  // Emits held `!P`/`!T` prefixes as limit hits (call on a read timeout).
  void flush_pending(std::vector<Reply>& out);
  // Forgets any partial line and held prefix (after reopening the port). Counters stay.
  void reset();

  const ReplyCounters& counters() const { return counters_; }

 private:
  void push_byte(char c, std::vector<Reply>& out);
  void end_line(std::vector<Reply>& out);
  void process_line(std::string_view line, std::vector<Reply>& out);
  void check_async_prefix(std::vector<Reply>& out);
  void emit_limit_hits(std::string_view axes, std::vector<Reply>& out);
  void emit_reset(std::string_view axes, std::vector<Reply>& out);

  std::array<char, kMaxLineBytes> line_{};
  std::size_t line_size_ = 0;
  bool overlong_ = false;
  // Axis letters of `!P`/`!T` seen at the start of the current line and not yet reported.
  std::array<char, 8> held_{};
  std::size_t held_size_ = 0;
  ReplyCounters counters_;
};

}  // namespace eyecontact::ptu
