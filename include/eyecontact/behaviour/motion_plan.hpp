#pragma once
// PTUCM's plans (paper §4.3): the FSM's head actions as PTU waypoints. HT and AWAY are one move;
// HS is centre+amplitude, centre−amplitude, centre. Each tick the loop hands in the latest PTU
// state; the planner sends the next waypoint once the unit acknowledged the previous one and
// stopped within tolerance, and reports the FSM command's seq as done after the last. Every
// waypoint is clamped to the pan limits and the speed limit here — the PTU is never commanded
// outside them, whatever a plan or a config says (the driver clamps again to what the unit
// reports). Deterministic, no heap, no clock reads.

#include <array>
#include <cstdint>

#include "eyecontact/behaviour/commands.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/observations.hpp"

namespace eyecontact {

// Paper Table 1: the moving head's pan range and top speed. No command leaves them, whatever
// a config or a plan says.
inline constexpr double kTable1PanMinRad = deg_to_rad(-159.0);
inline constexpr double kTable1PanMaxRad = deg_to_rad(159.0);
inline constexpr double kTable1MaxSpeedRadS = deg_to_rad(300.0);

struct MotionPlanParams {
  double pan_min_rad = kTable1PanMinRad;
  double pan_max_rad = kTable1PanMaxRad;
  double max_speed_rad_s = kTable1MaxSpeedRadS;
  double arrive_tolerance_rad = BehaviourConfig{}.arrive_tolerance_rad;

  static MotionPlanParams from_config(const Config& c);
  bool operator==(const MotionPlanParams&) const = default;
};

class MotionPlanner {
 public:
  explicit MotionPlanner(MotionPlanParams p = {}) : p_(p) {}

  // Starts the plan of an FSM head command (HT, HS, AWAY); other kinds are ignored. Replaces a
  // running plan (its seq never completes).
  void start(const Command& c);
  // Stops following the plan (operator abort is handled by the FSM's own AWAY; this is for
  // shutdown).
  void cancel() { active_ = false; }
  // A device fault: stop following the plan and fill `halt` (the PTU command that stops the
  // head). The waypoint in flight is sent again after resume(), so an interrupted HT or HS
  // finishes where it was going.
  void hold(PtuCommand& halt);
  void resume() { held_ = false; }
  bool held() const { return held_; }

  // One tick. `state` is the latest PTU state (null when none has arrived). Returns true with
  // `out` filled when a PTU command must be sent now.
  bool tick(const PtuState* state, PtuCommand& out);

  bool active() const { return active_; }
  // Active and not held: the head is being moved.
  bool moving() const { return active_ && !held_; }
  // The FSM seq of the last plan that reached its final waypoint (FsmInput::motion_done_seq).
  std::uint32_t done_seq() const { return done_seq_; }
  std::size_t waypoint_count() const { return count_; }
  // Waypoints that ended farther than the tolerance from where they were sent (clamped by the
  // unit's own limits).
  std::uint64_t short_stops() const { return short_stops_; }
  double waypoint_pan_rad(std::size_t i) const { return pan_[i]; }
  // The plan's first PtuCommand starts the driver's motion meter (PtuCommand::start_meter): the
  // meter in a PtuState measures this plan when its seq is meter_seq() (0 before any plan).
  std::uint32_t meter_seq() const { return meter_seq_; }
  // The FSM seq of the plan started last.
  std::uint32_t plan_seq() const { return fsm_seq_; }

 private:
  static constexpr std::size_t kMaxWaypoints = 3;

  MotionPlanParams p_;
  bool active_ = false;
  std::uint32_t fsm_seq_ = 0;
  std::uint32_t done_seq_ = 0;
  std::array<double, kMaxWaypoints> pan_{};
  double speed_rad_s_ = 0.0;
  std::size_t count_ = 0;
  std::size_t next_ = 0;       // next waypoint to send
  bool in_flight_ = false;     // a waypoint was sent and has not been reached
  bool held_ = false;
  std::uint32_t ptu_seq_ = 0;  // seq of the PtuCommand in flight (the planner's own counter)
  std::uint32_t next_ptu_seq_ = 1;
  std::uint64_t short_stops_ = 0;
  std::uint32_t meter_seq_ = 0;
  bool meter_started_ = false;
};

}  // namespace eyecontact
