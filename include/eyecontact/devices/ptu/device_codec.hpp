#pragma once
// Device side of the PTU-D46 ASCII protocol, sans I/O: the command tokenizer the emulator reads
// host bytes with, and the reply formatter it answers with (terse and verbose, B3/B5).
//
// Threading: none. Allocation: CommandTokenizer never allocates (fixed token buffer, the `@(…)`
// argument is kept in a fixed array); format_* append to a caller's string.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "eyecontact/devices/ptu/protocol.hpp"

namespace eyecontact::ptu {

enum class TokenStatus : std::uint8_t {
  kOk,
  kUnknownCommand,  // no such mnemonic, or a token too long to be one
  kBadArgument,     // a value where none is allowed, none where one is required, not an int32
};

struct DeviceCommand {
  TokenStatus status = TokenStatus::kOk;
  Op op = Op::kPanPosition;          // valid when status != kUnknownCommand
  std::optional<std::int32_t> value;  // B2: present = set, absent = query
};

// Parses one whitespace-free token ("PP1000", "tp-200", "_1", "@(38400,0,F)"): leading letters
// are the mnemonic (case-insensitive, B2), the rest a signed decimal value.
DeviceCommand parse_command_token(std::string_view token);

// Splits the host's byte stream into tokens on any whitespace (B9: space, CR or LF delimit; many
// commands per line). Feed one byte at a time so the caller can echo it first (B3).
class CommandTokenizer {
 public:
  static constexpr std::size_t kMaxTokenBytes = 32;  // longest legal token: `@(115200,100,T)`

  // Returns the command a delimiter completes; nullopt for a non-delimiter or an empty token.
  std::optional<DeviceCommand> push(char c);
  void reset() {
    size_ = 0;
    overlong_ = false;
  }

 private:
  std::array<char, kMaxTokenBytes> buf_{};
  std::size_t size_ = 0;
  bool overlong_ = false;
};

enum class Feedback : std::uint8_t { kTerse, kVerbose };

// ---- Reply formatting (every reply ends CR LF, B3) ---------------------------------------------

// `*` — a set or an action succeeded.
void format_ok(std::string& out);
// `* <value>` terse or the B5 sentence verbose, for an integer-valued query (PP, PO, PN, PX, PS,
// PU, PL, PA, PB, PD and their tilt twins).
void format_value(std::string& out, Feedback fb, Op query, std::int64_t value);
// `* 185.1428` / `* 185.1428 seconds arc per Pan position` (PR/TR, B5).
void format_resolution(std::string& out, Feedback fb, Axis axis, double arcsec_per_pos);
// `* <text>` for queries whose answer is text either way (V, O, L, C, E, F).
void format_text(std::string& out, std::string_view text);
// `! <message>`.
void format_error(std::string& out, std::string_view message);

// Error wording (B5; the forms the manual does not print are derived by analogy and marked so).
std::string position_limit_message(Axis axis, bool maximum, std::int32_t bound);
std::string speed_exceeds_message(Axis axis, std::int32_t upper_pos_s);
std::string speed_below_message(std::int32_t lower_pos_s);
inline constexpr std::string_view kIllegalCommandMessage = "Illegal command";    // not in B5
inline constexpr std::string_view kIllegalArgumentMessage = "Illegal argument";  // not in B5
inline constexpr std::string_view kBusyMessage = "Busy: initializing";           // not in B5

// Verbose strings of the text queries (B5).
inline constexpr std::string_view kD46VersionText =
    "Pan-Tilt Controller v2.12.1d1(C14/E), (C)2003 Directed Perception, Inc., All Rights "
    "Reserved";
inline constexpr std::string_view kD46VoltageText = "Input 30 VDC @ 86 degF";

}  // namespace eyecontact::ptu
