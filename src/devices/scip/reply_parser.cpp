#include "eyecontact/devices/scip/reply_parser.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>

#include "eyecontact/devices/scip/encoding.hpp"

namespace eyecontact::scip {

namespace {

bool is_status_char(char c) { return is_digit(c) || is_upper(c); }
bool is_printable(char c) { return c >= 0x20 && c <= 0x7E; }

// An echo starts with a 2-letter command symbol (A2) and is printable text. Status lines start
// with a digit, so they never pass; data lines sometimes do, which only matters after a loss.
bool plausible_echo(std::string_view line) {
  if (line.size() < 2 || !is_upper(line[0]) || !is_upper(line[1])) return false;
  return std::all_of(line.begin(), line.end(), is_printable);
}

}  // namespace

void ReplyParser::begin_reply() noexcept {
  used_ = 0;
  line_begin_ = 0;
  line_len_ = 0;
  reply_.echo_ = {};
  reply_.status_ = Status{};
  reply_.status_sum_ok_ = false;
  reply_.count_ = 0;
  reply_.bad_sums_ = 0;
  reply_.warnings_ = 0;
  info_lines_ = false;
  warn_only_ = false;
}

void ReplyParser::reset() noexcept {
  begin_reply();
  skip_line_ = false;
  has_reply_ = false;
  state_ = State::kEcho;
}

void ReplyParser::start_discard(bool skip_rest_of_line) noexcept {
  // Between replies there is nothing to resynchronise: an overlong line there is just noise, and
  // the next line may be a good echo. Inside a reply, drop up to the LF LF that ends it (A2).
  state_ = state_ == State::kEcho ? State::kEcho : State::kDiscard;
  skip_line_ = skip_rest_of_line;
  begin_reply();
}

std::size_t ReplyParser::feed(std::span<const char> bytes) noexcept {
  if (has_reply_) {
    has_reply_ = false;
    begin_reply();
  }
  const char* const data = bytes.data();
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  while (i < n) {
    const void* lf = std::memchr(data + i, '\n', n - i);
    const std::size_t end = lf ? static_cast<std::size_t>(static_cast<const char*>(lf) - data) : n;
    if (skip_line_) {
      stats_.discarded_bytes += end - i + (lf ? 1 : 0);
      i = lf ? end + 1 : n;
      if (lf) skip_line_ = false;
      continue;
    }
    const std::size_t chunk = end - i;
    if (line_len_ + chunk > kMaxReplyLineBytes) {
      ++stats_.overlong_lines;
      stats_.discarded_bytes += used_ + line_len_ + chunk + (lf ? 1 : 0);
      start_discard(lf == nullptr);
      i = lf ? end + 1 : n;
      continue;
    }
    if (line_begin_ + line_len_ + chunk > kMaxReplyBytes) {
      ++stats_.overlong_replies;
      stats_.discarded_bytes += used_ + line_len_ + chunk + (lf ? 1 : 0);
      start_discard(lf == nullptr);
      i = lf ? end + 1 : n;
      continue;
    }
    std::memcpy(buf_.data() + line_begin_ + line_len_, data + i, chunk);
    line_len_ += chunk;
    if (!lf) return n;
    i = end + 1;
    std::size_t len = line_len_;
    if (len > 0 && buf_[line_begin_ + len - 1] == '\r') --len;  // tolerate CR LF (A1)
    on_line(line_begin_, len);
    if (has_reply_) return i;
  }
  return n;
}

void ReplyParser::on_line(std::size_t begin, std::size_t len) noexcept {
  const std::string_view line(buf_.data() + begin, len);
  bool keep = false;
  switch (state_) {
    case State::kDiscard:
      if (len == 0) {
        state_ = State::kEcho;
        begin_reply();
        return;
      }
      stats_.discarded_bytes += len + 1;
      break;
    case State::kEcho:
      if (len == 0) {
        ++stats_.stray_empty_lines;
      } else if (plausible_echo(line)) {
        reply_.echo_ = line;
        const Command c = command_of(line);
        info_lines_ = c == Command::kVV || c == Command::kPP || c == Command::kII;
        warn_only_ = c == Command::kVV || c == Command::kII;
        state_ = State::kStatus;
        keep = true;
      } else {
        ++stats_.garbage_lines;
        stats_.discarded_bytes += len + 1;
      }
      break;
    case State::kStatus:
      if (len == 1 && is_printable(line[0])) {
        // SCIP 1.1 world: "0" after SCIP2.0, "E" for QT; no sum (A2, A3).
        reply_.status_ = Status::single(line[0]);
        reply_.status_sum_ok_ = true;
        state_ = State::kData;
      } else if (len == 3 && is_status_char(line[0]) && is_status_char(line[1])) {
        reply_.status_ = Status::two(line[0], line[1]);
        reply_.status_sum_ok_ = sum(line.substr(0, 2)) == line[2];
        if (!reply_.status_sum_ok_) ++stats_.bad_status;
        state_ = State::kData;
      } else if (len == 0) {
        ++stats_.bad_status;  // echo then LF LF: a reply without status
        state_ = State::kEcho;
        begin_reply();
        return;
      } else if (plausible_echo(line)) {
        // The "echo" before was noise; this line is the real one. Move it to the front.
        ++stats_.garbage_lines;
        stats_.discarded_bytes += used_;
        std::memmove(buf_.data(), buf_.data() + begin, len);
        used_ = 0;
        line_begin_ = 0;
        line_len_ = 0;
        state_ = State::kEcho;
        on_line(0, len);
        return;
      } else {
        ++stats_.bad_status;
        stats_.discarded_bytes += used_ + len + 1;
        start_discard(false);
        return;
      }
      break;
    case State::kData: {
      if (len == 0) {
        has_reply_ = true;
        ++stats_.replies;
        if (reply_.status_.classify() == StatusClass::kHardwareError) ++stats_.hardware_errors;
        state_ = State::kEcho;
        line_len_ = 0;
        return;
      }
      if (reply_.count_ == kMaxReplyLines) {
        ++stats_.overlong_replies;
        stats_.discarded_bytes += used_ + len + 1;
        start_discard(false);
        return;
      }
      ReplyLine rl;
      if (len >= 2) {
        rl.payload = line.substr(0, len - 1);
        std::string_view covered = rl.payload;
        // VV/PP/II: the sum covers "LABEL:value" without the ';' (A2).
        if (info_lines_ && !covered.empty() && covered.back() == ';') covered.remove_suffix(1);
        rl.sum_ok = sum(covered) == line[len - 1];
      } else {
        rl.payload = line.substr(0, 0);
        rl.sum_ok = false;  // a lone character cannot be payload + sum
      }
      if (!rl.sum_ok) {
        if (warn_only_) {
          ++reply_.warnings_;
          ++stats_.sum_warnings;
        } else {
          ++reply_.bad_sums_;
          ++stats_.bad_sum;
        }
      }
      reply_.lines_[reply_.count_++] = rl;
      keep = true;
      break;
    }
  }
  if (keep) used_ = begin + len;
  line_begin_ = used_;
  line_len_ = 0;
}

// ----- decoders -----------------------------------------------------------------------------

std::string_view to_string(DecodeError e) {
  switch (e) {
    case DecodeError::kNone: return "ok";
    case DecodeError::kNotAScan: return "not a scan";
    case DecodeError::kBadEcho: return "bad echo";
    case DecodeError::kBadStatus: return "bad status";
    case DecodeError::kNotIntact: return "sum error";
    case DecodeError::kBadTimestamp: return "bad timestamp";
    case DecodeError::kBadCharacter: return "bad character";
    case DecodeError::kLengthMismatch: return "length mismatch";
    case DecodeError::kTooManySteps: return "too many steps";
  }
  return "?";
}

DecodeError decode_scan(const Reply& reply, LaserScan& out, ScanInfo* info) noexcept {
  if (!is_scan_command(reply.command())) return DecodeError::kNotAScan;
  const std::optional<ScanEcho> echo = parse_scan_echo(reply.echo());
  if (!echo) return DecodeError::kBadEcho;
  const bool streaming = is_streaming_command(echo->command);
  const Status& st = reply.status();
  if (streaming && st.ok() && reply.line_count() == 0) return DecodeError::kNotAScan;  // MD ack
  if (streaming ? !st.data_follows() : !st.ok()) return DecodeError::kBadStatus;
  if (!reply.intact()) return DecodeError::kNotIntact;
  if (reply.line_count() == 0) return DecodeError::kBadTimestamp;
  const std::string_view ts = reply.line(0).payload;
  const std::optional<std::uint32_t> ms = ts.size() == 4 ? decode(ts) : std::nullopt;
  if (!ms) return DecodeError::kBadTimestamp;

  const ScanParams& p = echo->params;
  const int steps = p.end - p.start + 1;
  if (steps > static_cast<int>(LaserScan::kMaxSteps)) return DecodeError::kTooManySteps;
  const int values = scan_value_count(p);
  const int width = range_width(echo->command);
  std::size_t chars = 0;
  for (std::size_t i = 1; i < reply.line_count(); ++i) chars += reply.line(i).payload.size();
  if (chars != static_cast<std::size_t>(values) * static_cast<std::size_t>(width)) {
    return DecodeError::kLengthMismatch;
  }

  // Values straddle the 64-char lines (A7): decode the lines as one joined string, carrying the
  // partial value across line boundaries instead of copying the lines together.
  const int cluster = p.cluster == 0 ? 1 : p.cluster;
  std::uint16_t* dst = out.ranges_mm.data();
  int step_left = steps;
  std::uint32_t acc = 0;
  int have = 0;
  for (std::size_t i = 1; i < reply.line_count(); ++i) {
    for (char c : reply.line(i).payload) {
      if (!is_encoded_char(c)) return DecodeError::kBadCharacter;
      acc = (acc << 6) | (static_cast<std::uint32_t>(c) - 0x30u);
      if (++have < width) continue;
      const std::uint16_t v = static_cast<std::uint16_t>(std::min<std::uint32_t>(acc, 0xFFFF));
      acc = 0;
      have = 0;
      if (cluster == 1) {
        *dst++ = v;
      } else {
        const int n = std::min(cluster, step_left);
        std::fill_n(dst, n, v);
        dst += n;
        step_left -= n;
      }
    }
  }
  out.sensor_ms = *ms;
  out.first_step = p.start;
  out.count = static_cast<std::uint16_t>(steps);
  if (info) {
    info->echo = *echo;
    info->value_count = values;
  }
  return DecodeError::kNone;
}

std::optional<int> remaining_scans(std::string_view echo) {
  const std::optional<ScanEcho> e = parse_scan_echo(echo);
  if (!e || !is_streaming_command(e->command)) return std::nullopt;
  return e->params.count;
}

std::optional<std::string_view> find_field(const Reply& reply, std::string_view label) {
  for (std::size_t i = 0; i < reply.line_count(); ++i) {
    std::string_view s = reply.line(i).payload;
    if (s.size() <= label.size() || s.substr(0, label.size()) != label || s[label.size()] != ':') {
      continue;
    }
    s.remove_prefix(label.size() + 1);
    const std::size_t semi = s.rfind(';');
    if (semi != std::string_view::npos) s = s.substr(0, semi);
    return s;
  }
  return std::nullopt;
}

namespace {

std::optional<int> field_int(const Reply& r, std::string_view label) {
  const auto f = find_field(r, label);
  if (!f) return std::nullopt;
  std::string_view s = *f;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);  // SCIP 2.0 spec. p. 21 prints "ARES: 1024"
  int v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc{} || res.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

bool info_reply_ok(const Reply& r, Command c) {
  return r.command() == c && r.status().ok() && r.status_sum_ok();
}

}  // namespace

std::optional<VersionInfo> decode_vv(const Reply& r) {
  if (!info_reply_ok(r, Command::kVV)) return std::nullopt;
  const auto vend = find_field(r, "VEND");
  const auto prod = find_field(r, "PROD");
  const auto firm = find_field(r, "FIRM");
  const auto prot = find_field(r, "PROT");
  const auto seri = find_field(r, "SERI");
  if (!vend || !prod || !firm || !prot || !seri) return std::nullopt;
  return VersionInfo{std::string(*vend), std::string(*prod), std::string(*firm),
                     std::string(*prot), std::string(*seri)};
}

std::optional<SensorParams> decode_pp(const Reply& r) {
  if (!info_reply_ok(r, Command::kPP) || !r.intact()) return std::nullopt;
  const auto modl = find_field(r, "MODL");
  const auto dmin = field_int(r, "DMIN");
  const auto dmax = field_int(r, "DMAX");
  const auto ares = field_int(r, "ARES");
  const auto amin = field_int(r, "AMIN");
  const auto amax = field_int(r, "AMAX");
  const auto afrt = field_int(r, "AFRT");
  const auto scan = field_int(r, "SCAN");
  if (!modl || !dmin || !dmax || !ares || !amin || !amax || !afrt || !scan) return std::nullopt;
  return SensorParams{std::string(*modl), *dmin, *dmax, *ares, *amin, *amax, *afrt, *scan};
}

std::optional<SensorState> decode_ii(const Reply& r) {
  if (!info_reply_ok(r, Command::kII)) return std::nullopt;
  SensorState s;
  const std::pair<std::string_view, std::string*> fields[] = {
      {"MODL", &s.model},       {"LASR", &s.laser},    {"SCSP", &s.motor_speed},
      {"MESM", &s.measurement_mode}, {"SBPS", &s.bit_rate}, {"TIME", &s.time},
      {"STAT", &s.status}};
  for (const auto& [label, dst] : fields) {
    const auto f = find_field(r, label);
    if (!f) return std::nullopt;
    *dst = std::string(*f);
  }
  return s;
}

std::optional<std::uint32_t> decode_tm1(const Reply& r) {
  if (r.echo().substr(0, 3) != "TM1" || !r.status().ok() || !r.intact() || r.line_count() < 1) {
    return std::nullopt;
  }
  const std::string_view t = r.line(0).payload;
  if (t.size() != 4) return std::nullopt;
  return decode(t);
}

}  // namespace eyecontact::scip
