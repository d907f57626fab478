#pragma once
// What the operator console shows of a running session, in two parts:
//   ConsoleSnapshot — the loop's state at one tick: a plain, fixed-size, trivially copyable value
//     the 30 Hz tick fills without touching the heap and publishes through a LatestBox; the
//     console thread takes the newest and turns it into JSON (snapshot_json).
//   ConsoleScene — what does not change during a session (the room, the devices' poses, the
//     paintings in simulation, the SRM's field-of-view limits), made once from the config.
// Radians and metres inside; the JSON carries degrees (`*_deg`), metres (`*_m`) and seconds
// (`*_s`), as the experiment record does (docs/console.md lists every field).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/tracking/scan_points.hpp"

namespace eyecontact::console {

// A short name (an FSM state, an action) without the heap.
struct ShortName {
  std::array<char, 24> text{};
  std::uint8_t len = 0;
  void set(std::string_view s) {
    len = static_cast<std::uint8_t>(s.size() < text.size() ? s.size() : text.size());
    for (std::size_t i = 0; i < len; ++i) text[i] = s[i];
  }
  std::string_view view() const { return {text.data(), len}; }
};

struct ConsoleDevice {
  bool watched = false;  // configured (a device set to none is not)
  bool up = false;
  std::uint8_t last_fault = 0;  // DeviceFault of its last failure (0: none)
  std::uint64_t downs = 0;
  std::uint64_t garbage = 0;
};

// The laser's points of the newest scan, room frame, every second step at most.
struct ConsolePoints {
  static constexpr std::size_t kMax = 400;
  std::uint16_t count = 0;
  std::array<float, kMax> x_m{}, y_m{};
};

struct ConsoleSnapshot {
  double t_s = 0.0;  // session time of the tick
  std::uint64_t tick = 0;
  bool sim = false;
  // The SRM's verdict.
  bool have_situation = false;
  SituationEstimate situation;
  // The eye-contact FSM.
  ShortName fsm_state;
  bool holding = false;             // the FSM holds for a device fault
  bool action_running = false;
  ShortName action;                 // the running action (HT, HS, RT, BLINK, AWAY)
  std::uint32_t action_seq = 0;
  double action_since_s = 0.0;      // session time the running action started
  bool episode_started = false;
  ShortName episode_outcome;        // empty while the episode runs
  // The inputs the loop has.
  bool have_bodies = false;
  BodySet bodies;                   // bodies[0] is the target
  bool have_head = false;
  HeadObservation head;
  bool have_ptu = false;
  PtuState ptu;
  bool have_gaze = false;
  bool gaze_crossing = false;
  // The loop's health.
  std::uint64_t ticks = 0, overruns = 0, missed_ticks = 0;
  double period_mean_ms = 0.0, period_max_ms = 0.0, period_p99_ms = 0.0;
  double cost_mean_ms = 0.0, cost_max_ms = 0.0;
  std::uint64_t records_lost = 0;
  // Devices: laser, ptu, camera, fdm (devices/fault_monitor.hpp's order).
  std::array<ConsoleDevice, 4> devices{};
  std::uint64_t faults = 0;
};

struct ConsoleScene {
  bool sim = false;
  std::string session;
  std::string condition;
  Pose2 laser;
  Pose2 robot_head;       // the pan axis; yaw is pan 0
  double room_depth_m = 0.0, room_width_m = 0.0;  // sim: the emulated room (0: unknown)
  double participant_x_m = 0.0, participant_y_m = 0.0;  // sim: the seat
  bool have_paintings = false;
  std::array<Pose2, SimPaintingsConfig::kCount> paintings{};  // sim: centres, room frame
  // The SRM's field-of-view limits around the participant's head direction.
  double cfov_rad = 0.0, npfov_rad = 0.0, fpfov_rad = 0.0;
};

// The scan's points in the room frame, at most ConsolePoints::kMax (every n-th step).
void scan_to_console_points(const LaserScan& scan, const LaserGeometry& geometry,
                            ConsolePoints& out);

// The scene of a session with this config (`simulated`: the sim's room and paintings).
ConsoleScene scene_from_config(const Config& config, bool simulated, std::string session,
                               std::string condition);

// JSON texts (UTF-8), the console's wire format.
// `points`: the newest scan's (the console thread's, never the tick's); null: none.
std::string snapshot_json(const ConsoleSnapshot& s, const ConsolePoints* points = nullptr);
std::string scene_json(const ConsoleScene& s);

}  // namespace eyecontact::console
