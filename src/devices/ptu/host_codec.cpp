#include "eyecontact/devices/ptu/host_codec.hpp"

#include <charconv>
#include <stdexcept>

#include "text_util.hpp"

namespace eyecontact::ptu {

// ---- Encoding ----------------------------------------------------------------------------------

namespace {

void append_lower_mnemonic(std::string& out, Op op) {
  for (const char c : mnemonic(op)) out.push_back(detail::to_lower(c));
}

}  // namespace

void encode_command(std::string& out, Op op) {
  const OpForm form = op_info(op).form;
  if (form == OpForm::kValueOnly || form == OpForm::kSpecial) {
    throw std::invalid_argument("ptu::encode_command: " + std::string(mnemonic(op)) +
                                " needs a value");
  }
  append_lower_mnemonic(out, op);
  out.push_back(' ');  // B2: drivers send one space after each command
}

void encode_command(std::string& out, Op op, std::int32_t value) {
  const OpForm form = op_info(op).form;
  if (form != OpForm::kQueryOrSet && form != OpForm::kValueOnly) {
    throw std::invalid_argument("ptu::encode_command: " + std::string(mnemonic(op)) +
                                " takes no value");
  }
  append_lower_mnemonic(out, op);
  std::array<char, 16> digits{};
  const auto res = std::to_chars(digits.data(), digits.data() + digits.size(), value);
  out.append(digits.data(), res.ptr);
  out.push_back(' ');
}

std::string encode_command(Op op) {
  std::string s;
  encode_command(s, op);
  return s;
}

std::string encode_command(Op op, std::int32_t value) {
  std::string s;
  encode_command(s, op, value);
  return s;
}

// ---- Reply classification ----------------------------------------------------------------------

DeviceError classify_error(std::string_view message) {
  // "speed" first: the speed errors also contain "positions/sec" (B5).
  if (detail::contains_ci(message, "speed")) return DeviceError::kSpeedLimit;
  if (detail::contains_ci(message, "allowable") || detail::contains_ci(message, "position")) {
    return DeviceError::kPositionLimit;
  }
  if (detail::contains_ci(message, "busy") || detail::contains_ci(message, "initializ")) {
    return DeviceError::kBusy;
  }
  if (detail::contains_ci(message, "command")) return DeviceError::kIllegalCommand;
  if (detail::contains_ci(message, "argument") || detail::contains_ci(message, "value")) {
    return DeviceError::kIllegalArgument;
  }
  return DeviceError::kOther;
}

namespace {

// Axis letters of the reset replies: both axes (`R`), and the single-axis forms FLIR v3 prints
// for RP/RT (B7, the INDI driver). The `*` follows the last letter.
constexpr std::array<std::string_view, 3> kResetPatterns{"TTPP", "PP", "TT"};

bool is_reset_pattern(std::string_view held) {
  for (const auto p : kResetPatterns) {
    if (held == p) return true;
  }
  return false;
}

bool is_reset_prefix(std::string_view held) {
  for (const auto p : kResetPatterns) {
    if (p.starts_with(held)) return true;
  }
  return false;
}

// An echoed command token (B3 echo): a known mnemonic with an optional signed integer, a unit
// selection `_n`, a baud change `@(…)` or the help `?`.
bool is_echo_token(std::string_view tok) {
  if (tok.empty()) return false;
  if (tok == "?") return true;
  if (tok[0] == '@') return tok.size() >= 2 && tok[1] == '(';
  std::size_t i = 0;
  if (tok[0] == '_') {
    i = 1;
  } else {
    while (i < tok.size() && detail::is_alpha(tok[i])) ++i;
    if (!op_from_mnemonic(tok.substr(0, i))) return false;
  }
  std::string_view rest = tok.substr(i);
  if (rest.empty()) return tok[0] != '_';
  if (rest[0] == '-' || rest[0] == '+') rest.remove_prefix(1);
  if (rest.empty()) return false;
  for (const char c : rest) {
    if (!detail::is_digit(c)) return false;
  }
  return true;
}

bool all_echo_tokens(std::string_view text) {
  bool any = false;
  while (true) {
    text = detail::trim_left(text);
    if (text.empty()) return any;
    const std::size_t end = text.find_first_of(" \t");
    const std::string_view tok = text.substr(0, end);
    if (!is_echo_token(tok)) return false;
    any = true;
    if (end == std::string_view::npos) return true;
    text.remove_prefix(end);
  }
}

// A whole token that is a decimal number: [+-]digits[.digits].
std::optional<double> parse_number_token(std::string_view tok) {
  std::string_view body = tok;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  if (body.empty() || !detail::is_digit(body[0])) return std::nullopt;
  std::size_t dots = 0;
  for (const char c : body) {
    if (c == '.') {
      ++dots;
    } else if (!detail::is_digit(c)) {
      return std::nullopt;
    }
  }
  if (dots > 1) return std::nullopt;
  double v = 0.0;
  const auto res = std::from_chars(body.data(), body.data() + body.size(), v);
  if (res.ec != std::errc{} || res.ptr != body.data() + body.size()) return std::nullopt;
  return negative ? -v : v;
}

// B3/B5: take the first numeric token, whatever the wording around it.
std::optional<double> first_number(std::string_view text) {
  while (true) {
    text = detail::trim_left(text);
    if (text.empty()) return std::nullopt;
    const std::size_t end = text.find_first_of(" \t");
    if (auto v = parse_number_token(text.substr(0, end))) return v;
    if (end == std::string_view::npos) return std::nullopt;
    text.remove_prefix(end);
  }
}

bool printable(std::string_view line) {
  for (const char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t') || u >= 0x7f) return false;
  }
  return true;
}

}  // namespace

// ---- ReplyParser --------------------------------------------------------------------------------

std::vector<Reply> ReplyParser::feed(std::string_view bytes) {
  std::vector<Reply> out;
  feed(bytes, out);
  return out;
}

void ReplyParser::feed(std::string_view bytes, std::vector<Reply>& out) {
  for (const char c : bytes) push_byte(c, out);
}

void ReplyParser::flush_pending(std::vector<Reply>& out) {
  if (held_size_ == 0) return;
  emit_limit_hits(std::string_view(held_.data(), held_size_), out);
  held_size_ = 0;
}

void ReplyParser::reset() {
  line_size_ = 0;
  held_size_ = 0;
  overlong_ = false;
}

void ReplyParser::push_byte(char c, std::vector<Reply>& out) {
  if (c == '\n' || c == '\r') {
    end_line(out);
    return;
  }
  if (overlong_) return;
  if (line_size_ == line_.size()) {
    // hokuyo_node #16 ("buffer filled without end of line") is the failure to avoid: count the
    // line, drop it, and resynchronise at the next line end.
    overlong_ = true;
    ++counters_.overlong_lines;
    ++counters_.garbage_lines;
    line_size_ = 0;
    flush_pending(out);
    return;
  }
  line_[line_size_++] = c;
  check_async_prefix(out);
}

void ReplyParser::check_async_prefix(std::vector<Reply>& out) {
  if (line_size_ == 1) {
    if (line_[0] == '!') return;  // could be `!P`, `!T` or `! message`: wait for the next byte
    if (line_[0] == '*' && held_size_ > 0) {
      const std::string_view held(held_.data(), held_size_);
      held_size_ = 0;
      if (is_reset_pattern(held)) {
        // The reset reply has no line end of its own (B3): the line is complete here.
        emit_reset(held, out);
        line_size_ = 0;
        return;
      }
      emit_limit_hits(held, out);  // `!P* 100`: a limit hit prefixing a normal reply
      return;
    }
    flush_pending(out);
    return;
  }
  if (line_size_ == 2 && line_[0] == '!') {
    if (line_[1] == 'P' || line_[1] == 'T') {
      if (held_size_ == held_.size()) flush_pending(out);
      held_[held_size_++] = line_[1];
      line_size_ = 0;
      if (!is_reset_prefix(std::string_view(held_.data(), held_size_))) flush_pending(out);
      return;
    }
    flush_pending(out);
  }
}

void ReplyParser::end_line(std::vector<Reply>& out) {
  flush_pending(out);
  if (overlong_) {
    overlong_ = false;
    line_size_ = 0;
    return;
  }
  if (line_size_ == 0) return;
  const std::string_view line(line_.data(), line_size_);
  line_size_ = 0;
  process_line(line, out);
}

void ReplyParser::process_line(std::string_view line, std::vector<Reply>& out) {
  auto garbage = [&] {
    ++counters_.garbage_lines;
    Reply r;
    r.kind = ReplyKind::kUnsolicited;
    r.text = std::string(line);
    out.push_back(std::move(r));
  };
  if (!printable(line)) {
    garbage();
    return;
  }
  const std::string_view trimmed = detail::trim(line);
  if (trimmed.empty()) return;

  const std::size_t mark = trimmed.find_first_of("*!");
  const std::string_view prefix = trimmed.substr(0, mark);
  if (!detail::trim(prefix).empty()) {
    // Text before the reply marker must be our own echoed commands (B3 echo: `PP * 100`);
    // anything else (`Initializing...*`, `### PAN-TILT CONTROLLER`) is not a reply (C #13).
    if (!all_echo_tokens(prefix)) {
      garbage();
      return;
    }
    ++counters_.echo_lines;
  }
  if (mark == std::string_view::npos) return;  // an echo-only line (CR delimiter → CR LF)

  std::string_view rest = trimmed.substr(mark);
  // Limit-hit prefixes after an echo (`R !T!T!P!P*` with echo on) are only seen here.
  std::array<char, 8> axes{};
  std::size_t n_axes = 0;
  while (rest.size() >= 2 && rest[0] == '!' && (rest[1] == 'P' || rest[1] == 'T') &&
         n_axes < axes.size()) {
    axes[n_axes++] = rest[1];
    rest.remove_prefix(2);
  }
  if (n_axes > 0) {
    const std::string_view held(axes.data(), n_axes);
    if (!rest.empty() && rest[0] == '*' && is_reset_pattern(held) &&
        detail::trim(rest.substr(1)).empty()) {
      emit_reset(held, out);
      return;
    }
    emit_limit_hits(held, out);
    rest = detail::trim_left(rest);
    if (rest.empty()) return;
  }

  if (rest[0] == '*') {
    Reply r;
    r.kind = ReplyKind::kSuccess;
    const std::string_view text = detail::trim(rest.substr(1));
    r.text = std::string(text);
    r.value = first_number(text);
    ++counters_.successes;
    out.push_back(std::move(r));
    return;
  }
  if (rest[0] == '!') {
    Reply r;
    r.kind = ReplyKind::kFailure;
    const std::string_view text = detail::trim(rest.substr(1));
    r.text = std::string(text);
    r.error = classify_error(text);
    ++counters_.failures;
    ++counters_.failures_by_kind[static_cast<std::size_t>(r.error)];
    out.push_back(std::move(r));
    return;
  }
  garbage();
}

void ReplyParser::emit_limit_hits(std::string_view axes, std::vector<Reply>& out) {
  for (const char a : axes) {
    Reply r;
    r.kind = ReplyKind::kLimitHit;
    if (a == 'P') {
      r.axes.pan = true;
      ++counters_.limit_hits_pan;
    } else {
      r.axes.tilt = true;
      ++counters_.limit_hits_tilt;
    }
    out.push_back(std::move(r));
  }
}

void ReplyParser::emit_reset(std::string_view axes, std::vector<Reply>& out) {
  Reply r;
  r.kind = ReplyKind::kResetComplete;
  for (const char a : axes) {
    if (a == 'P') r.axes.pan = true;
    if (a == 'T') r.axes.tilt = true;
  }
  ++counters_.resets;
  out.push_back(std::move(r));
}

}  // namespace eyecontact::ptu
