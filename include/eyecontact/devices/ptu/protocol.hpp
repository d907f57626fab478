#pragma once
// PTU-D46 ASCII protocol vocabulary shared by both sides of the wire: the host codec (driver)
// and the device codec + model (emulator). One command table, so the two sides cannot drift
// apart. Byte-level facts: docs/protocols.md Part B ("B2" etc. below refer to it).

#include <cstdint>
#include <optional>
#include <string_view>

namespace eyecontact::ptu {

enum class Axis : std::uint8_t { kPan, kTilt };

// The axis word of the verbose replies ("Current Pan position is …", B5).
constexpr std::string_view axis_word(Axis axis) { return axis == Axis::kPan ? "Pan" : "Tilt"; }

// The manual's example unit, a PTU-D46-17 (B7; "D46 manual" = the PTU-D46 User's Manual v2.14,
// "D300 manual" = the PTU-D300 manual). A driver queries the real values at start-up
// (PR/TR, PN/PX/TN/TX, PU/PL, B7 "Always query"); these only seed the emulator's Params.
inline constexpr double kD46ResolutionArcsecPerPos = 185.1428;  // D46 manual p. 15, half step
inline constexpr std::int32_t kD46PanMinPos = -3090;            // D46 manual p. 16
inline constexpr std::int32_t kD46PanMaxPos = 3090;             // D46 manual p. 16
inline constexpr std::int32_t kD46TiltMinPos = -907;            // D46 manual p. 16
inline constexpr std::int32_t kD46TiltMaxPos = 604;             // D46 manual p. 16
inline constexpr std::int32_t kD46UpperSpeedPosS = 2902;        // PU, D46 manual p. 23
inline constexpr std::int32_t kD46LowerSpeedPosS = 31;          // PL, D46 manual p. 23
inline constexpr std::int32_t kD46BaseSpeedPosS = 1000;         // PB default, D46 manual p. 22
inline constexpr std::int32_t kD46AccelPosS2 = 2000;            // PA default, D300 manual p. 23

// Step modes (`WP`/`WT` + a mode letter, D46 p. 29): half step is the factory mode; in full step
// a position is twice the angle (two half steps), so PR doubles and the limits, counted in
// positions, halve. The controller's bounds stay in positions per second, which makes the
// angular speeds double: PU 2902 pos/s is ≈ 298°/s in full step, the 300°/s of the PTU-D46-17
// datasheet and of the paper's robot head (Table 1).
enum class StepMode : std::uint8_t { kHalf, kFull };
inline constexpr double kD46FullStepResolutionArcsecPerPos = 2.0 * kD46ResolutionArcsecPerPos;

// What `R` prints when both axes have been re-homed: 9 bytes, no line end of its own (B3).
inline constexpr std::string_view kResetCompleteBytes = "!T!T!P!P*";
// Replies end CR LF on real units (B3; the INDI driver's captures); the manual writes CR only.
inline constexpr std::string_view kLineEnd = "\r\n";

// Every command either side knows. The mnemonic table in protocol.cpp is the single source
// of the spelling; the comments give the B4 meaning.
enum class Op : std::uint8_t {
  kPanPosition,        // PP: set absolute target / query current position
  kTiltPosition,       // TP
  kPanOffset,          // PO: set relative offset / query desired position
  kTiltOffset,         // TO
  kPanResolution,      // PR: arc-seconds per position
  kTiltResolution,     // TR
  kPanMin,             // PN: limits found at reset
  kPanMax,             // PX
  kTiltMin,            // TN
  kTiltMax,            // TX
  kPanSpeed,           // PS: desired speed, pos/s
  kTiltSpeed,          // TS
  kPanUpperSpeed,      // PU
  kPanLowerSpeed,      // PL
  kTiltUpperSpeed,     // TU
  kTiltLowerSpeed,     // TL
  kPanAccel,           // PA: pos/s^2
  kTiltAccel,          // TA
  kPanBaseSpeed,       // PB: start-up speed
  kTiltBaseSpeed,      // TB
  kPanDeltaSpeed,      // PD: set delta speed / query current speed
  kTiltDeltaSpeed,     // TD
  kLimitQuery,         // L
  kLimitEnable,        // LE
  kLimitDisable,       // LD
  kControlQuery,       // C
  kControlIndependent, // CI
  kControlVelocity,    // CV
  kImmediate,          // I
  kSlaved,             // S
  kAwait,              // A
  kHalt,               // H
  kHaltPan,            // HP
  kHaltTilt,           // HT
  kReset,              // R
  kResetModeEnable,    // RE  (B7: mode selectors on the D46; the manuals and drivers disagree)
  kResetModeDisable,   // RD
  kResetModePan,       // RP
  kResetModeTilt,      // RT
  kEchoQuery,          // E
  kEchoEnable,         // EE
  kEchoDisable,        // ED
  kFeedbackQuery,      // F
  kTerse,              // FT
  kVerbose,            // FV
  kVersion,            // V
  kVoltage,            // O: input voltage and temperature
  kSaveDefaults,       // DS
  kRestoreDefaults,    // DR
  kFactoryDefaults,    // DF
  kSelectUnit,         // _<n>: RS-485 unit selection (B1)
  kHostBaud,           // @(<baud>,<delay>,<T|F>) (B1)
};

// How a command takes a value (B2: no value = query, value = set).
enum class OpForm : std::uint8_t {
  kAction,      // never a value (LE, A, R, …)
  kQuery,       // never a value, answers with a result (PR, V, …)
  kQueryOrSet,  // no value = query, value = set (PP, PS, …)
  kValueOnly,   // a value is required (_n)
  kSpecial,     // its own argument syntax (@(…))
};

struct OpInfo {
  Op op;
  std::string_view mnemonic;  // upper case, as the manual prints it
  OpForm form;
};

// The table entry of an op (total: every Op has one).
const OpInfo& op_info(Op op);
constexpr std::string_view mnemonic(Op op);
// Looks a mnemonic up, case-insensitively (B2: input is case-insensitive).
std::optional<Op> op_from_mnemonic(std::string_view letters);
// The axis an axis command acts on (PP → pan, TS → tilt), nullopt for unit-wide commands.
std::optional<Axis> op_axis(Op op);
// The pan or tilt twin of a per-axis op given as its pan form (axis_op(kPanSpeed, kTilt) == kTiltSpeed).
Op axis_op(Op pan_op, Axis axis);

// Spelling, kept inline so mnemonic() is usable in constant expressions.
constexpr std::string_view mnemonic(Op op) {
  switch (op) {
    case Op::kPanPosition: return "PP";
    case Op::kTiltPosition: return "TP";
    case Op::kPanOffset: return "PO";
    case Op::kTiltOffset: return "TO";
    case Op::kPanResolution: return "PR";
    case Op::kTiltResolution: return "TR";
    case Op::kPanMin: return "PN";
    case Op::kPanMax: return "PX";
    case Op::kTiltMin: return "TN";
    case Op::kTiltMax: return "TX";
    case Op::kPanSpeed: return "PS";
    case Op::kTiltSpeed: return "TS";
    case Op::kPanUpperSpeed: return "PU";
    case Op::kPanLowerSpeed: return "PL";
    case Op::kTiltUpperSpeed: return "TU";
    case Op::kTiltLowerSpeed: return "TL";
    case Op::kPanAccel: return "PA";
    case Op::kTiltAccel: return "TA";
    case Op::kPanBaseSpeed: return "PB";
    case Op::kTiltBaseSpeed: return "TB";
    case Op::kPanDeltaSpeed: return "PD";
    case Op::kTiltDeltaSpeed: return "TD";
    case Op::kLimitQuery: return "L";
    case Op::kLimitEnable: return "LE";
    case Op::kLimitDisable: return "LD";
    case Op::kControlQuery: return "C";
    case Op::kControlIndependent: return "CI";
    case Op::kControlVelocity: return "CV";
    case Op::kImmediate: return "I";
    case Op::kSlaved: return "S";
    case Op::kAwait: return "A";
    case Op::kHalt: return "H";
    case Op::kHaltPan: return "HP";
    case Op::kHaltTilt: return "HT";
    case Op::kReset: return "R";
    case Op::kResetModeEnable: return "RE";
    case Op::kResetModeDisable: return "RD";
    case Op::kResetModePan: return "RP";
    case Op::kResetModeTilt: return "RT";
    case Op::kEchoQuery: return "E";
    case Op::kEchoEnable: return "EE";
    case Op::kEchoDisable: return "ED";
    case Op::kFeedbackQuery: return "F";
    case Op::kTerse: return "FT";
    case Op::kVerbose: return "FV";
    case Op::kVersion: return "V";
    case Op::kVoltage: return "O";
    case Op::kSaveDefaults: return "DS";
    case Op::kRestoreDefaults: return "DR";
    case Op::kFactoryDefaults: return "DF";
    case Op::kSelectUnit: return "_";
    case Op::kHostBaud: return "@";
  }
  return "";
}

}  // namespace eyecontact::ptu
