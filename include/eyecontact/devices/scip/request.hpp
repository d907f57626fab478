#pragma once
// SCIP 2.0 requests (host → sensor), docs/protocols.md A2 and A5. The host side encodes them; the
// sensor side (the emulator) frames the incoming bytes into lines and parses them, answering
// malformed ones with the status codes of A3.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "eyecontact/devices/scip/status.hpp"

namespace eyecontact::scip {

enum class Command : std::uint8_t {
  kUnknown,
  kMD, kMS,  // continuous / multiple scans, 3-char / 2-char ranges
  kGD, kGS,  // latest single scan, 3-char / 2-char ranges
  kQT, kBM, kRS,
  kPP, kVV, kII,
  kTM,  // TM0 / TM1 / TM2 (time adjust mode)
  kSS,  // bit rate
  kCR,  // motor speed
  kHS,  // high sensitivity
  kScip20,  // the "SCIP2.0" switch from SCIP 1.1
};

std::string_view to_string(Command c);  // "MD", …, "SCIP2.0"; "??" for kUnknown
// The command a line (an echo or a request) starts with, judged by its first characters only.
Command command_of(std::string_view line);
// Width in characters of one range value: 3 for MD/GD, 2 for MS/GS, 0 otherwise (A4, A7).
int range_width(Command c);
bool is_scan_command(Command c);  // MD/MS/GD/GS
bool is_streaming_command(Command c);  // MD/MS

inline constexpr std::size_t kMaxTagChars = 16;  // A2
// Longest request we accept: "MD" + 13 digits + ";" + 16-char tag = 32; leave slack for junk
// that still deserves an error status instead of silence.
inline constexpr std::size_t kMaxRequestBytes = 64;

// MD/MS/GD/GS fields (A5). interval/count are only sent for MD/MS.
struct ScanParams {
  std::uint16_t start = 0;  // first step
  std::uint16_t end = 0;    // last step (inclusive)
  std::uint8_t cluster = 1;  // 00..99; 00 behaves as 1 (A5)
  std::uint8_t interval = 0;  // 0..9 scans skipped between outputs
  std::uint8_t count = 0;  // 00 = unlimited; in scan blocks the field is the REMAINING count
  friend bool operator==(const ScanParams&, const ScanParams&) = default;
};

// Number of values a scan block carries: ceil((end − start + 1) / cluster), cluster 0 → 1 (A7).
constexpr int scan_value_count(const ScanParams& p) {
  if (p.end < p.start) return 0;
  const int c = p.cluster == 0 ? 1 : p.cluster;
  return (p.end - p.start + 1 + c - 1) / c;
}

struct Request {
  Command command = Command::kUnknown;
  ScanParams scan;           // MD/MS/GD/GS
  int code = 0;              // TM0/1/2, CRnn, HSn
  std::uint32_t bit_rate = 0;  // SSbbbbbb
  std::string tag;           // the ;string without ';' (empty when absent)

  static Request md(ScanParams p, std::string_view tag = {});
  static Request ms(ScanParams p, std::string_view tag = {});
  static Request gd(ScanParams p, std::string_view tag = {});
  static Request gs(ScanParams p, std::string_view tag = {});
  static Request simple(Command c, std::string_view tag = {});  // QT BM RS PP VV II SCIP2.0
  static Request tm(int code, std::string_view tag = {});
  static Request ss(std::uint32_t bit_rate, std::string_view tag = {});
  static Request cr(int speed, std::string_view tag = {});
  static Request hs(int mode, std::string_view tag = {});
};

// Host side. The request text followed by LF. A field that does not fit its fixed width, an
// invalid tag or kUnknown is a programmer error: throws std::invalid_argument.
std::string encode_request(const Request& r);

// Whether a ;string tag is acceptable (A2): ≤ 16 of letters, digits, space, '.', '_', '+', '@'.
Status check_tag(std::string_view tag);

// Sensor side: one request line (terminator removed). On success `status` is "00" and
// `request` is filled; otherwise `status` is the code the sensor answers with (A3/A5):
// 0E undefined command, 0C too short, 0D extra characters, 0G/0H bad ;string, and the
// per-command 01..07 parameter errors (MD/MS: 01 start, 02 end, 03 cluster non-numeric,
// 04 end out of range, 05 end < start, 06 interval, 07 count; TM/HS/SS/CR: 01 invalid,
// SS/CR: 02 unsupported value). State-dependent codes (BM 02, TM 02..04, SS 03) are the model's.
struct ParsedRequest {
  Request request;
  Status status = kStatusOk;
  bool ok() const { return status.ok(); }
};
ParsedRequest parse_request(std::string_view line);

// The scan fields of an MD/MS/GD/GS echo line, without allocating (used on every scan block).
struct ScanEcho {
  Command command = Command::kUnknown;
  ScanParams params;
  std::string_view tag;  // view into the echo
};
std::optional<ScanEcho> parse_scan_echo(std::string_view echo);

// Sensor side framing: splits host bytes into request lines. LF, CR or CR LF end a line; empty
// lines are ignored (so CR LF is simply CR + an ignored empty line) (A2, A10). A line longer than
// kMaxRequestBytes is dropped up to its terminator and counted.
class RequestFramer {
 public:
  // Calls on_line(std::string_view) for every complete line; the view is valid during the call.
  template <class F>
  void feed(std::span<const char> bytes, F&& on_line) {
    for (char c : bytes) {
      if (c == '\n' || c == '\r') {
        if (overlong_) {
          overlong_ = false;
        } else if (len_ > 0) {
          on_line(std::string_view(buf_.data(), len_));
        }
        len_ = 0;
      } else if (overlong_) {
        // still inside the overlong line: drop
      } else if (len_ == buf_.size()) {
        overlong_ = true;
        ++overlong_lines_;
        len_ = 0;
      } else {
        buf_[len_++] = c;
      }
    }
  }
  std::uint64_t overlong_lines() const { return overlong_lines_; }
  void reset() { len_ = 0; overlong_ = false; }

 private:
  std::array<char, kMaxRequestBytes> buf_{};
  std::size_t len_ = 0;
  bool overlong_ = false;
  std::uint64_t overlong_lines_ = 0;
};

}  // namespace eyecontact::scip
