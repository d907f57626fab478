#pragma once
// What the eye-contact FSM asks of the actuators in one tick (PTUCM, EBM, speech). Plain values;
// a CommandList has a fixed capacity so the tick never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace eyecontact {

struct Command {
  enum class Kind : std::uint8_t {
    kHeadTurn,   // HT: pan to pan_rad at speed_rad_s (paper: 120°/s)
    kHeadShake,  // HS: pan_rad ± amplitude_rad and back to pan_rad at speed_rad_s (240°/s)
    kSay,        // RT: say `text`
    kBlink,      // BLINK: blink the eyes for duration_s (about 1 blink/s, paper Table 1)
    kAway,       // AWAY: pan to the rest direction pan_rad at speed_rad_s
  };
  Kind kind = Kind::kHeadTurn;
  // Increasing per FSM; completion feedback names the seq it completes (FsmInput).
  std::uint32_t seq = 0;
  double pan_rad = 0.0;        // relative to the robot head's pan zero (frames.robot_head yaw)
  double speed_rad_s = 0.0;
  double amplitude_rad = 0.0;  // HS only
  double duration_s = 0.0;     // BLINK only
  std::string_view text;       // RT only; points into the FSM's params (lives as long as it)
};

class CommandList {
 public:
  static constexpr std::size_t kCapacity = 4;

  // False (and the command dropped) when full; the FSM issues at most two per tick.
  bool push(const Command& c) {
    if (count_ == kCapacity) return false;
    items_[count_++] = c;
    return true;
  }
  void clear() { count_ = 0; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const Command& operator[](std::size_t i) const { return items_[i]; }
  const Command* begin() const { return items_.data(); }
  const Command* end() const { return items_.data() + count_; }

 private:
  std::array<Command, kCapacity> items_{};
  std::size_t count_ = 0;
};

}  // namespace eyecontact
