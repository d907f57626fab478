#pragma once
// SCIP 2.0 status codes (docs/protocols.md A3): the 2-character code of every reply's second line,
// or the 1-character status of the SCIP 1.1 world (the "SCIP2.0" switch reply, the 'E' a SCIP 1.1
// sensor answers to QT).

#include <array>
#include <string_view>

namespace eyecontact::scip {

enum class StatusClass {
  kAccepted,        // "00" (A3)
  kDataFollows,     // "99": an MD/MS scan block (A3, A7)
  kRequestError,    // "0A".."0Z": framing, undefined command, ;string errors, busy (A3)
  kParameterError,  // "01".."09": command-specific parameter or state error (A3, per command)
  kStateError,      // "10".."20": e.g. "10" = GD/GS while the laser is off (A3)
  kStoppedToVerify, // "21".."49": MD/MS stopped to verify an error (A3)
  kHardwareError,   // "50".."97": laser or motor trouble (A3)
  kResumed,         // "98": MD/MS resumed after the laser was confirmed normal (A3)
  kScip11,          // a 1-character status (SCIP 1.1 world; "0" = switch accepted) (A2, A3)
  kUnknown,         // anything else
};

std::string_view to_string(StatusClass c);

struct Status {
  std::array<char, 2> code{'0', '0'};
  bool one_char = false;  // SCIP 1.1 style status without sum; code[0] only

  static constexpr Status two(char a, char b) { return Status{{a, b}, false}; }
  static constexpr Status single(char a) { return Status{{a, '\0'}, true}; }
  static constexpr Status from(std::string_view s) {
    return s.size() == 1 ? single(s[0]) : two(s.size() > 0 ? s[0] : '?', s.size() > 1 ? s[1] : '?');
  }

  std::string_view text() const { return {code.data(), one_char ? 1u : 2u}; }
  // The numeric value of a two-digit code, or -1 ("0A", 1-char statuses...).
  int number() const;
  StatusClass classify() const;
  bool ok() const { return !one_char && code[0] == '0' && code[1] == '0'; }
  bool data_follows() const { return !one_char && code[0] == '9' && code[1] == '9'; }
  friend constexpr bool operator==(const Status&, const Status&) = default;
};

// Common codes, named for what the emulator and drivers use them for (A3, A5).
inline constexpr Status kStatusOk = Status::two('0', '0');
inline constexpr Status kStatusScanData = Status::two('9', '9');
inline constexpr Status kStatusBusy = Status::two('0', 'B');          // same command repeated
inline constexpr Status kStatusTooShort = Status::two('0', 'C');      // insufficient parameters
inline constexpr Status kStatusExtraChars = Status::two('0', 'D');    // SIM's reading of 0D
inline constexpr Status kStatusUndefined = Status::two('0', 'E');     // undefined command
inline constexpr Status kStatusTagTooLong = Status::two('0', 'G');    // ;string > 16 chars
inline constexpr Status kStatusTagInvalid = Status::two('0', 'H');    // ;string bad characters
inline constexpr Status kStatusLaserOff = Status::two('1', '0');      // GD/GS with laser off
inline constexpr Status kStatusScip11 = Status::single('E');          // SCIP 1.1 answer to QT (A3)
inline constexpr Status kStatusSwitched = Status::single('0');        // SCIP2.0 switch reply (A2)

}  // namespace eyecontact::scip
