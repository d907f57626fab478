#include "eyecontact/devices/ptu/protocol.hpp"

#include <array>
#include <cstddef>

#include "text_util.hpp"

namespace eyecontact::ptu {
namespace {

using F = OpForm;

// Forms from B4: positions, speeds, accelerations and bounds are query-or-set; resolution,
// limits found at reset and the version are queries; the rest are plain actions.
constexpr std::array kOpTable{
    OpInfo{Op::kPanPosition, mnemonic(Op::kPanPosition), F::kQueryOrSet},
    OpInfo{Op::kTiltPosition, mnemonic(Op::kTiltPosition), F::kQueryOrSet},
    OpInfo{Op::kPanOffset, mnemonic(Op::kPanOffset), F::kQueryOrSet},
    OpInfo{Op::kTiltOffset, mnemonic(Op::kTiltOffset), F::kQueryOrSet},
    OpInfo{Op::kPanResolution, mnemonic(Op::kPanResolution), F::kQuery},
    OpInfo{Op::kTiltResolution, mnemonic(Op::kTiltResolution), F::kQuery},
    OpInfo{Op::kPanMin, mnemonic(Op::kPanMin), F::kQuery},
    OpInfo{Op::kPanMax, mnemonic(Op::kPanMax), F::kQuery},
    OpInfo{Op::kTiltMin, mnemonic(Op::kTiltMin), F::kQuery},
    OpInfo{Op::kTiltMax, mnemonic(Op::kTiltMax), F::kQuery},
    OpInfo{Op::kPanSpeed, mnemonic(Op::kPanSpeed), F::kQueryOrSet},
    OpInfo{Op::kTiltSpeed, mnemonic(Op::kTiltSpeed), F::kQueryOrSet},
    OpInfo{Op::kPanUpperSpeed, mnemonic(Op::kPanUpperSpeed), F::kQueryOrSet},
    OpInfo{Op::kPanLowerSpeed, mnemonic(Op::kPanLowerSpeed), F::kQueryOrSet},
    OpInfo{Op::kTiltUpperSpeed, mnemonic(Op::kTiltUpperSpeed), F::kQueryOrSet},
    OpInfo{Op::kTiltLowerSpeed, mnemonic(Op::kTiltLowerSpeed), F::kQueryOrSet},
    OpInfo{Op::kPanAccel, mnemonic(Op::kPanAccel), F::kQueryOrSet},
    OpInfo{Op::kTiltAccel, mnemonic(Op::kTiltAccel), F::kQueryOrSet},
    OpInfo{Op::kPanBaseSpeed, mnemonic(Op::kPanBaseSpeed), F::kQueryOrSet},
    OpInfo{Op::kTiltBaseSpeed, mnemonic(Op::kTiltBaseSpeed), F::kQueryOrSet},
    OpInfo{Op::kPanDeltaSpeed, mnemonic(Op::kPanDeltaSpeed), F::kQueryOrSet},
    OpInfo{Op::kTiltDeltaSpeed, mnemonic(Op::kTiltDeltaSpeed), F::kQueryOrSet},
    OpInfo{Op::kLimitQuery, mnemonic(Op::kLimitQuery), F::kQuery},
    OpInfo{Op::kLimitEnable, mnemonic(Op::kLimitEnable), F::kAction},
    OpInfo{Op::kLimitDisable, mnemonic(Op::kLimitDisable), F::kAction},
    OpInfo{Op::kControlQuery, mnemonic(Op::kControlQuery), F::kQuery},
    OpInfo{Op::kControlIndependent, mnemonic(Op::kControlIndependent), F::kAction},
    OpInfo{Op::kControlVelocity, mnemonic(Op::kControlVelocity), F::kAction},
    OpInfo{Op::kImmediate, mnemonic(Op::kImmediate), F::kAction},
    OpInfo{Op::kSlaved, mnemonic(Op::kSlaved), F::kAction},
    OpInfo{Op::kAwait, mnemonic(Op::kAwait), F::kAction},
    OpInfo{Op::kHalt, mnemonic(Op::kHalt), F::kAction},
    OpInfo{Op::kHaltPan, mnemonic(Op::kHaltPan), F::kAction},
    OpInfo{Op::kHaltTilt, mnemonic(Op::kHaltTilt), F::kAction},
    OpInfo{Op::kReset, mnemonic(Op::kReset), F::kAction},
    OpInfo{Op::kResetModeEnable, mnemonic(Op::kResetModeEnable), F::kAction},
    OpInfo{Op::kResetModeDisable, mnemonic(Op::kResetModeDisable), F::kAction},
    OpInfo{Op::kResetModePan, mnemonic(Op::kResetModePan), F::kAction},
    OpInfo{Op::kResetModeTilt, mnemonic(Op::kResetModeTilt), F::kAction},
    OpInfo{Op::kEchoQuery, mnemonic(Op::kEchoQuery), F::kQuery},
    OpInfo{Op::kEchoEnable, mnemonic(Op::kEchoEnable), F::kAction},
    OpInfo{Op::kEchoDisable, mnemonic(Op::kEchoDisable), F::kAction},
    OpInfo{Op::kFeedbackQuery, mnemonic(Op::kFeedbackQuery), F::kQuery},
    OpInfo{Op::kTerse, mnemonic(Op::kTerse), F::kAction},
    OpInfo{Op::kVerbose, mnemonic(Op::kVerbose), F::kAction},
    OpInfo{Op::kVersion, mnemonic(Op::kVersion), F::kQuery},
    OpInfo{Op::kVoltage, mnemonic(Op::kVoltage), F::kQuery},
    OpInfo{Op::kSaveDefaults, mnemonic(Op::kSaveDefaults), F::kAction},
    OpInfo{Op::kRestoreDefaults, mnemonic(Op::kRestoreDefaults), F::kAction},
    OpInfo{Op::kFactoryDefaults, mnemonic(Op::kFactoryDefaults), F::kAction},
    OpInfo{Op::kSelectUnit, mnemonic(Op::kSelectUnit), F::kValueOnly},
    OpInfo{Op::kHostBaud, mnemonic(Op::kHostBaud), F::kSpecial},
};

// The table is indexed by the enum value; a compile-time check keeps them in step.
constexpr bool table_in_enum_order() {
  for (std::size_t i = 0; i < kOpTable.size(); ++i) {
    if (static_cast<std::size_t>(kOpTable[i].op) != i) return false;
  }
  return true;
}
static_assert(table_in_enum_order(), "kOpTable must list the ops in enum order");
static_assert(kOpTable.size() == static_cast<std::size_t>(Op::kHostBaud) + 1);

bool equals_upper(std::string_view upper, std::string_view any_case) {
  if (upper.size() != any_case.size()) return false;
  for (std::size_t i = 0; i < upper.size(); ++i) {
    if (upper[i] != detail::to_upper(any_case[i])) return false;
  }
  return true;
}

}  // namespace

const OpInfo& op_info(Op op) {
  const auto i = static_cast<std::size_t>(op);
  return i < kOpTable.size() ? kOpTable[i] : kOpTable[0];
}

std::optional<Op> op_from_mnemonic(std::string_view letters) {
  if (letters.empty() || letters.size() > 2) return std::nullopt;
  for (const OpInfo& info : kOpTable) {
    if (equals_upper(info.mnemonic, letters)) return info.op;
  }
  return std::nullopt;
}

std::optional<Axis> op_axis(Op op) {
  switch (op) {
    case Op::kPanPosition: case Op::kPanOffset: case Op::kPanResolution: case Op::kPanMin:
    case Op::kPanMax: case Op::kPanSpeed: case Op::kPanUpperSpeed: case Op::kPanLowerSpeed:
    case Op::kPanAccel: case Op::kPanBaseSpeed: case Op::kPanDeltaSpeed: case Op::kHaltPan:
      return Axis::kPan;
    case Op::kTiltPosition: case Op::kTiltOffset: case Op::kTiltResolution: case Op::kTiltMin:
    case Op::kTiltMax: case Op::kTiltSpeed: case Op::kTiltUpperSpeed: case Op::kTiltLowerSpeed:
    case Op::kTiltAccel: case Op::kTiltBaseSpeed: case Op::kTiltDeltaSpeed: case Op::kHaltTilt:
      return Axis::kTilt;
    default:
      return std::nullopt;
  }
}

Op axis_op(Op pan_op, Axis axis) {
  if (axis == Axis::kPan) return pan_op;
  switch (pan_op) {
    case Op::kPanPosition: return Op::kTiltPosition;
    case Op::kPanOffset: return Op::kTiltOffset;
    case Op::kPanResolution: return Op::kTiltResolution;
    case Op::kPanMin: return Op::kTiltMin;
    case Op::kPanMax: return Op::kTiltMax;
    case Op::kPanSpeed: return Op::kTiltSpeed;
    case Op::kPanUpperSpeed: return Op::kTiltUpperSpeed;
    case Op::kPanLowerSpeed: return Op::kTiltLowerSpeed;
    case Op::kPanAccel: return Op::kTiltAccel;
    case Op::kPanBaseSpeed: return Op::kTiltBaseSpeed;
    case Op::kPanDeltaSpeed: return Op::kTiltDeltaSpeed;
    case Op::kHaltPan: return Op::kHaltTilt;
    default: return pan_op;
  }
}

}  // namespace eyecontact::ptu
