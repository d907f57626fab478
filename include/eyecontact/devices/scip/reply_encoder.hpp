#pragma once
// Sensor side of SCIP 2.0 replies (docs/protocols.md A2, A6, A7): what the emulator writes. Every
// function appends to `out` so a caller can build a whole burst in one preallocated string.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/status.hpp"

namespace eyecontact::scip {

// "<echo>\n".
void append_echo(std::string& out, std::string_view echo);
// "<st><sum>\n", or "<c>\n" for a 1-char (SCIP 1.1) status, which carries no sum (A2).
void append_status(std::string& out, const Status& status);
// "<payload><sum>\n" (sum over the payload, A2).
void append_data_line(std::string& out, std::string_view payload);
// "LABEL:value;<sum>\n" with the sum over "LABEL:value", excluding the ';' (A2, A6).
void append_info_line(std::string& out, std::string_view label, std::string_view value);
// echo + status + empty line: a complete reply without data.
void append_simple_reply(std::string& out, std::string_view echo, const Status& status);

// Writes an arbitrary payload as data lines of at most 64 chars, each with its own sum (A7).
// put() never allocates beyond `out`'s growth; finish() closes the last, possibly short, line.
class DataLineWriter {
 public:
  explicit DataLineWriter(std::string& out) : out_(out) {}
  void put(char c) {
    out_.push_back(c);
    sum_ += static_cast<unsigned char>(c);
    if (++len_ == kDataLineChars) close_line();
  }
  void put(std::string_view s) {
    for (char c : s) put(c);
  }
  void finish() {
    if (len_ > 0) close_line();
  }

 private:
  void close_line() {
    out_.push_back(
        static_cast<char>((sum_ & kSixBitMask) + static_cast<std::uint32_t>(kEncodingOffset)));
    out_.push_back('\n');
    sum_ = 0;
    len_ = 0;
  }
  std::string& out_;
  std::uint32_t sum_ = 0;
  std::size_t len_ = 0;
};

// The echo of an MD/MS per-scan block: the request echo with the count digits (the last two
// before any ;tag) replaced by the remaining scans (A7). An echo too short to hold them is
// returned unchanged.
std::string scan_block_echo(std::string_view request_echo, int remaining);

// A complete scan block / GD reply: echo, status, timestamp line, data lines, empty line (A7).
// `values` are the per-value ranges (already clustered), `width` 3 (MD/GD) or 2 (MS/GS).
void append_scan_reply(std::string& out, std::string_view echo, const Status& status,
                       std::uint32_t timestamp_ms, std::span<const std::uint16_t> values,
                       int width);

// Merges adjacent steps as the sensor does for cluster > 1: the minimum valid (≥ dmin) value of
// each group, or the smallest error code when none is valid (A5). `ranges_by_step[s]` is the
// range of step s; writes scan_value_count(p) values to out (which must be large enough) and
// returns how many it wrote.
std::size_t cluster_ranges(std::span<const std::uint16_t> ranges_by_step, const ScanParams& p,
                           std::uint16_t dmin_mm, std::span<std::uint16_t> out);

// The URG-04LX identity replies of A6.
struct UrgIdentity {
  std::string vendor = "Hokuyo Automatic Co.,Ltd.";
  std::string product = "SOKUIKI Sensor URG-04LX";
  std::string firmware = "3.1.00(18/Jan./2007)";
  std::string protocol = "SCIP 2.0";
  std::string serial = "H0614967";
  std::string model = "URG-04LX(Hokuyo Automatic Co.,Ltd.)";
};
void append_vv_reply(std::string& out, std::string_view echo, const UrgIdentity& id);
void append_pp_reply(std::string& out, std::string_view echo, const UrgIdentity& id);
struct UrgStateText {  // the II fields (A6)
  bool laser_on = false;
  std::string motor_speed = "Initial(600[rpm])<-Default setting by user";
  std::string measurement_mode = "IDLE";
  std::string bit_rate = "19200[bps]<-Default setting by user";
  std::string time = "000000";
  std::string status = "Sensor works well.";
};
void append_ii_reply(std::string& out, std::string_view echo, const UrgIdentity& id,
                     const UrgStateText& state);

}  // namespace eyecontact::scip
