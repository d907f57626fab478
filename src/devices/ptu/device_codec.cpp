#include "eyecontact/devices/ptu/device_codec.hpp"

#include <charconv>
#include <limits>

#include "text_util.hpp"

namespace eyecontact::ptu {

DeviceCommand parse_command_token(std::string_view token) {
  DeviceCommand cmd;
  if (token.empty()) {
    cmd.status = TokenStatus::kUnknownCommand;
    return cmd;
  }
  if (token[0] == '@') {
    // `@(<baud>,<delay>,<T|F>)` (B1). The emulator only records that it was asked; a pty has
    // no baud rate.
    cmd.op = Op::kHostBaud;
    if (token.size() < 3 || token[1] != '(' || token.back() != ')') {
      cmd.status = TokenStatus::kBadArgument;
    }
    return cmd;
  }
  std::size_t letters = 0;
  if (token[0] == '_') {
    cmd.op = Op::kSelectUnit;
    letters = 1;
  } else {
    while (letters < token.size() && detail::is_alpha(token[letters])) ++letters;
    const auto op = op_from_mnemonic(token.substr(0, letters));
    if (!op) {
      cmd.status = TokenStatus::kUnknownCommand;
      return cmd;
    }
    cmd.op = *op;
  }
  std::string_view digits = token.substr(letters);
  const OpForm form = op_info(cmd.op).form;
  if (digits.empty()) {
    if (form == OpForm::kValueOnly) cmd.status = TokenStatus::kBadArgument;
    return cmd;
  }
  if (form != OpForm::kQueryOrSet && form != OpForm::kValueOnly) {
    cmd.status = TokenStatus::kBadArgument;
    return cmd;
  }
  bool negative = false;
  if (digits[0] == '+' || digits[0] == '-') {
    negative = digits[0] == '-';
    digits.remove_prefix(1);
  }
  std::int64_t magnitude = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude);
  constexpr std::int64_t kMaxMagnitude =
      static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::max()) + 1;
  if (digits.empty() || res.ec != std::errc{} || res.ptr != digits.data() + digits.size() ||
      magnitude < 0 || magnitude > kMaxMagnitude) {
    cmd.status = TokenStatus::kBadArgument;
    return cmd;
  }
  const std::int64_t v = negative ? -magnitude : magnitude;
  if (v > std::numeric_limits<std::int32_t>::max()) {
    cmd.status = TokenStatus::kBadArgument;
    return cmd;
  }
  cmd.value = static_cast<std::int32_t>(v);
  return cmd;
}

std::optional<DeviceCommand> CommandTokenizer::push(char c) {
  if (!detail::is_space(c)) {
    if (size_ < buf_.size()) {
      buf_[size_++] = c;
    } else {
      overlong_ = true;
    }
    return std::nullopt;
  }
  if (size_ == 0) return std::nullopt;
  DeviceCommand cmd;
  if (overlong_) {
    cmd.status = TokenStatus::kUnknownCommand;
  } else {
    cmd = parse_command_token(std::string_view(buf_.data(), size_));
  }
  reset();
  return cmd;
}

// ---- Formatting ---------------------------------------------------------------------------------

namespace {

void append_int(std::string& out, std::int64_t v) {
  std::array<char, 24> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), res.ptr);
}

void append_fixed4(std::string& out, double v) {
  std::array<char, 48> buf{};
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, 4);
  if (res.ec == std::errc{}) out.append(buf.data(), res.ptr);
}

// Sentence around the value of a verbose reply, B5. Where the manual prints no example the
// wording is ours, built like its neighbours (marked "derived").
struct Sentence {
  std::string_view before;  // after "* ", before the axis word
  std::string_view middle;  // after the axis word, before the value
  std::string_view after;   // after the value
};

Sentence verbose_sentence(Op query) {
  switch (query) {
    case Op::kPanPosition: case Op::kTiltPosition:
      return {"Current ", " position is ", ""};                    // D46-15
    case Op::kPanOffset: case Op::kTiltOffset:
      return {"Target ", " position is ", ""};                     // E-series wording [HM]
    case Op::kPanMin: case Op::kTiltMin:
      return {"Minimum ", " position is ", ""};                    // D46-16
    case Op::kPanMax: case Op::kTiltMax:
      return {"Maximum ", " position is ", ""};                    // D46-16
    case Op::kPanSpeed: case Op::kTiltSpeed:
      return {"Target ", " speed is ", " positions/sec"};          // derived
    case Op::kPanUpperSpeed: case Op::kTiltUpperSpeed:
      return {"Maximum ", " speed is ", " positions/sec"};         // D46-23
    case Op::kPanLowerSpeed: case Op::kTiltLowerSpeed:
      return {"Minimum ", " speed is ", " positions/sec"};         // D46-23
    case Op::kPanAccel: case Op::kTiltAccel:
      return {"", " acceleration is ", " positions/sec^2"};        // D300 manual p. 23
    case Op::kPanBaseSpeed: case Op::kTiltBaseSpeed:
      return {"Current ", " base speed is ", " positions/sec"};    // D46-22
    case Op::kPanDeltaSpeed: case Op::kTiltDeltaSpeed:
      return {"Current ", " speed is ", " positions/sec"};         // D300 manual p. 22
    default:
      return {"", " value is ", ""};
  }
}

}  // namespace

void format_ok(std::string& out) {
  out.push_back('*');
  out.append(kLineEnd);
}

void format_value(std::string& out, Feedback fb, Op query, std::int64_t value) {
  out.append("* ");
  if (fb == Feedback::kVerbose) {
    const Sentence s = verbose_sentence(query);
    out.append(s.before);
    out.append(axis_word(op_axis(query).value_or(Axis::kPan)));
    out.append(s.middle);
    append_int(out, value);
    out.append(s.after);
  } else {
    append_int(out, value);
  }
  out.append(kLineEnd);
}

void format_resolution(std::string& out, Feedback fb, Axis axis, double arcsec_per_pos) {
  out.append("* ");
  append_fixed4(out, arcsec_per_pos);
  if (fb == Feedback::kVerbose) {
    out.append(" seconds arc per ");  // D46 v2.14 wording (B5); D300 drops the axis word
    out.append(axis_word(axis));
    out.append(" position");
  }
  out.append(kLineEnd);
}

void format_text(std::string& out, std::string_view text) {
  out.append("* ");
  out.append(text);
  out.append(kLineEnd);
}

void format_error(std::string& out, std::string_view message) {
  out.append("! ");
  out.append(message);
  out.append(kLineEnd);
}

std::string position_limit_message(Axis axis, bool maximum, std::int32_t bound) {
  // D46-16 prints the maximum form; the minimum form is derived by analogy.
  std::string s = maximum ? "Maximum allowable " : "Minimum allowable ";
  s += axis_word(axis);
  s += " position is ";
  append_int(s, bound);
  return s;
}

std::string speed_exceeds_message(Axis axis, std::int32_t upper_pos_s) {
  std::string s(axis_word(axis));  // D46-23 prints the Pan form
  s += " speed cannot exceed ";
  append_int(s, upper_pos_s);
  s += " positions/sec";
  return s;
}

std::string speed_below_message(std::int32_t lower_pos_s) {
  std::string s = "Motor speed cannot be less than ";  // D46-23
  append_int(s, lower_pos_s);
  s += " pos/sec";
  return s;
}

}  // namespace eyecontact::ptu
