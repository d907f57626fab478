#include "eyecontact/devices/scip/status.hpp"

#include "eyecontact/devices/scip/encoding.hpp"

namespace eyecontact::scip {

std::string_view to_string(StatusClass c) {
  switch (c) {
    case StatusClass::kAccepted: return "accepted";
    case StatusClass::kDataFollows: return "data follows";
    case StatusClass::kRequestError: return "request error";
    case StatusClass::kParameterError: return "parameter error";
    case StatusClass::kStateError: return "state error";
    case StatusClass::kStoppedToVerify: return "stopped to verify an error";
    case StatusClass::kHardwareError: return "hardware error";
    case StatusClass::kResumed: return "resumed";
    case StatusClass::kScip11: return "SCIP 1.1 status";
    case StatusClass::kUnknown: break;
  }
  return "unknown";
}

int Status::number() const {
  if (one_char || !is_digit(code[0]) || !is_digit(code[1])) return -1;
  return (code[0] - '0') * 10 + (code[1] - '0');
}

// Ranges from docs/protocols.md A3.
StatusClass Status::classify() const {
  if (one_char) return StatusClass::kScip11;
  if (code[0] == '0' && is_upper(code[1])) return StatusClass::kRequestError;
  const int n = number();
  if (n < 0) return StatusClass::kUnknown;
  if (n == 0) return StatusClass::kAccepted;
  if (n <= 9) return StatusClass::kParameterError;
  if (n <= 20) return StatusClass::kStateError;
  if (n <= 49) return StatusClass::kStoppedToVerify;
  if (n <= 97) return StatusClass::kHardwareError;
  if (n == 98) return StatusClass::kResumed;
  return StatusClass::kDataFollows;  // 99
}

}  // namespace eyecontact::scip
