#include "eyecontact/devices/scip/request.hpp"

#include <stdexcept>

#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace eyecontact::scip {

namespace {

constexpr std::string_view kScip20Text = "SCIP2.0";

struct Symbol {
  std::string_view text;
  Command command;
};
constexpr Symbol kSymbols[] = {
    {"MD", Command::kMD}, {"MS", Command::kMS}, {"GD", Command::kGD}, {"GS", Command::kGS},
    {"QT", Command::kQT}, {"BM", Command::kBM}, {"RS", Command::kRS}, {"PP", Command::kPP},
    {"VV", Command::kVV}, {"II", Command::kII}, {"TM", Command::kTM}, {"SS", Command::kSS},
    {"CR", Command::kCR}, {"HS", Command::kHS},
};

// Bit rates SS accepts (A5, SCIP 2.0 specification p. 16).
constexpr std::uint32_t kBitRates[] = {19200, 38400, 57600, 115200, 250000, 500000, 750000};

// Fixed-width ASCII decimal; -1 when any character is not a digit.
int parse_digits(std::string_view s) {
  if (s.empty()) return -1;
  int v = 0;
  for (char c : s) {
    if (!is_digit(c)) return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}

void append_digits(std::string& out, long value, int width, const char* what) {
  long limit = 1;
  for (int i = 0; i < width; ++i) limit *= 10;
  if (value < 0 || value >= limit) {
    throw std::invalid_argument(std::string("SCIP request field ") + what + " = " +
                                std::to_string(value) + " does not fit " +
                                std::to_string(width) + " digits");
  }
  char buf[8];
  for (int i = width - 1; i >= 0; --i) {
    buf[i] = static_cast<char>('0' + value % 10);
    value /= 10;
  }
  out.append(buf, static_cast<std::size_t>(width));
}

bool tag_char_ok(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || is_digit(c) || c == ' ' ||
         c == '.' || c == '_' || c == '+' || c == '@';
}

Request with(Command c, std::string_view tag) {
  Request r;
  r.command = c;
  r.tag = std::string(tag);
  return r;
}

// The 13 (MD/MS) or 10 (GD/GS) digits of the scan fields; statuses per A3/A5.
Status parse_scan_fields(std::string_view f, bool streaming, int max_step, ScanParams& p) {
  const std::size_t need = streaming ? 13 : 10;
  if (f.size() < need) return kStatusTooShort;
  if (f.size() > need) return kStatusExtraChars;
  const int start = parse_digits(f.substr(0, 4));
  if (start < 0) return Status::two('0', '1');
  const int end = parse_digits(f.substr(4, 4));
  if (end < 0) return Status::two('0', '2');
  const int cluster = parse_digits(f.substr(8, 2));
  if (cluster < 0) return Status::two('0', '3');
  int interval = 0;
  int count = 0;
  if (streaming) {
    interval = parse_digits(f.substr(10, 1));
    if (interval < 0) return Status::two('0', '6');
    count = parse_digits(f.substr(11, 2));
    if (count < 0) return Status::two('0', '7');
  }
  if (end > max_step) return Status::two('0', '4');
  if (end < start) return Status::two('0', '5');
  p.start = static_cast<std::uint16_t>(start);
  p.end = static_cast<std::uint16_t>(end);
  p.cluster = static_cast<std::uint8_t>(cluster);
  p.interval = static_cast<std::uint8_t>(interval);
  p.count = static_cast<std::uint8_t>(count);
  return kStatusOk;
}

// Commands with one small numeric field: width digits; `valid` decides 01 vs 02.
template <class Valid>
Status parse_code_field(std::string_view f, std::size_t width, int& code, Valid valid) {
  if (f.size() < width) return kStatusTooShort;
  if (f.size() > width) return kStatusExtraChars;
  const int v = parse_digits(f);
  if (v < 0) return Status::two('0', '1');
  const Status s = valid(v);
  if (s.ok()) code = v;
  return s;
}

}  // namespace

std::string_view to_string(Command c) {
  if (c == Command::kScip20) return kScip20Text;
  for (const auto& s : kSymbols) {
    if (s.command == c) return s.text;
  }
  return "??";
}

Command command_of(std::string_view line) {
  if (line.substr(0, kScip20Text.size()) == kScip20Text) return Command::kScip20;
  const std::string_view head = line.substr(0, 2);
  for (const auto& s : kSymbols) {
    if (s.text == head) return s.command;
  }
  return Command::kUnknown;
}

int range_width(Command c) {
  switch (c) {
    case Command::kMD:
    case Command::kGD: return 3;
    case Command::kMS:
    case Command::kGS: return 2;
    default: return 0;
  }
}
bool is_scan_command(Command c) { return range_width(c) != 0; }
bool is_streaming_command(Command c) { return c == Command::kMD || c == Command::kMS; }

namespace {
Request scan_request(Command c, ScanParams p, std::string_view tag) {
  Request r = Request::simple(c, tag);
  r.scan = p;
  return r;
}
}  // namespace

Request Request::md(ScanParams p, std::string_view tag) { return scan_request(Command::kMD, p, tag); }
Request Request::ms(ScanParams p, std::string_view tag) { return scan_request(Command::kMS, p, tag); }
Request Request::gd(ScanParams p, std::string_view tag) { return scan_request(Command::kGD, p, tag); }
Request Request::gs(ScanParams p, std::string_view tag) { return scan_request(Command::kGS, p, tag); }
Request Request::simple(Command c, std::string_view tag) { return with(c, tag); }
Request Request::tm(int code, std::string_view tag) {
  Request r = with(Command::kTM, tag);
  r.code = code;
  return r;
}
Request Request::ss(std::uint32_t bit_rate, std::string_view tag) {
  Request r = with(Command::kSS, tag);
  r.bit_rate = bit_rate;
  return r;
}
Request Request::cr(int speed, std::string_view tag) {
  Request r = with(Command::kCR, tag);
  r.code = speed;
  return r;
}
Request Request::hs(int mode, std::string_view tag) {
  Request r = with(Command::kHS, tag);
  r.code = mode;
  return r;
}

Status check_tag(std::string_view tag) {
  if (tag.size() > kMaxTagChars) return kStatusTagTooLong;
  for (char c : tag) {
    if (!tag_char_ok(c)) return kStatusTagInvalid;
  }
  return kStatusOk;
}

std::string encode_request(const Request& r) {
  if (r.command == Command::kUnknown) throw std::invalid_argument("SCIP request without command");
  if (!check_tag(r.tag).ok()) {
    throw std::invalid_argument("SCIP ;string tag '" + r.tag +
                                "' is not ≤ 16 of letters, digits, space, . _ + @");
  }
  std::string out(to_string(r.command));
  out.reserve(32);
  switch (r.command) {
    case Command::kMD:
    case Command::kMS:
    case Command::kGD:
    case Command::kGS:
      append_digits(out, r.scan.start, 4, "start");
      append_digits(out, r.scan.end, 4, "end");
      append_digits(out, r.scan.cluster, 2, "cluster");
      if (is_streaming_command(r.command)) {
        append_digits(out, r.scan.interval, 1, "interval");
        append_digits(out, r.scan.count, 2, "count");
      }
      break;
    case Command::kTM: append_digits(out, r.code, 1, "TM code"); break;
    case Command::kSS: append_digits(out, r.bit_rate, 6, "bit rate"); break;
    case Command::kCR: append_digits(out, r.code, 2, "motor speed"); break;
    case Command::kHS: append_digits(out, r.code, 1, "sensitivity"); break;
    default: break;
  }
  if (!r.tag.empty()) {
    out += ';';
    out += r.tag;
  }
  out += '\n';
  return out;
}

ParsedRequest parse_request(std::string_view line) {
  ParsedRequest p;
  const std::size_t semi = line.find(';');
  const std::string_view body = line.substr(0, semi);
  if (semi != std::string_view::npos) {
    const std::string_view tag = line.substr(semi + 1);
    p.status = check_tag(tag);
    if (!p.status.ok()) return p;
    p.request.tag = std::string(tag);
  }
  if (body == kScip20Text) {
    p.request.command = Command::kScip20;
    return p;
  }
  const Command c = body.size() >= 2 ? command_of(body) : Command::kUnknown;
  if (c == Command::kUnknown || c == Command::kScip20) {
    p.status = kStatusUndefined;
    return p;
  }
  p.request.command = c;
  const std::string_view fields = body.substr(2);
  switch (c) {
    case Command::kMD:
    case Command::kMS:
    case Command::kGD:
    case Command::kGS:
      p.status =
          parse_scan_fields(fields, is_streaming_command(c), kUrg04lxMaxStep, p.request.scan);
      break;
    case Command::kTM:
      p.status = parse_code_field(fields, 1, p.request.code, [](int v) {
        return v <= 2 ? kStatusOk : Status::two('0', '1');
      });
      break;
    case Command::kHS:
      p.status = parse_code_field(fields, 1, p.request.code, [](int v) {
        return v <= 1 ? kStatusOk : Status::two('0', '1');
      });
      break;
    case Command::kCR:
      p.status = parse_code_field(fields, 2, p.request.code, [](int v) {
        return (v <= 10 || v == 99) ? kStatusOk : Status::two('0', '2');
      });
      break;
    case Command::kSS: {
      int rate = 0;
      p.status = parse_code_field(fields, 6, rate, [](int v) {
        for (std::uint32_t b : kBitRates) {
          if (static_cast<std::uint32_t>(v) == b) return kStatusOk;
        }
        return Status::two('0', '2');
      });
      p.request.bit_rate = static_cast<std::uint32_t>(rate);
      break;
    }
    default:  // QT BM RS PP VV II take no parameters
      if (!fields.empty()) p.status = kStatusExtraChars;
      break;
  }
  return p;
}

std::optional<ScanEcho> parse_scan_echo(std::string_view echo) {
  const Command c = command_of(echo);
  if (!is_scan_command(c)) return std::nullopt;
  const std::size_t semi = echo.find(';');
  const std::string_view fields = echo.substr(2, semi == std::string_view::npos ? semi : semi - 2);
  ScanEcho e;
  e.command = c;
  // Remaining-scans "count" may be 00 in blocks; range checks are the sensor's business, but an
  // echo whose end < start cannot describe any data.
  if (!parse_scan_fields(fields, is_streaming_command(c), 9999, e.params).ok()) return std::nullopt;
  if (semi != std::string_view::npos) e.tag = echo.substr(semi + 1);
  return e;
}

}  // namespace eyecontact::scip
