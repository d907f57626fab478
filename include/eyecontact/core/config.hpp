#pragma once
// The typed configuration of eyecontact. Every key lives in exactly one place: the describe()
// function in src/core/config.cpp, which both the YAML reader (with validation) and the writer
// (the effective config copied into each session folder) walk. Defaults are the member
// initialisers below; config/eyecontact.yaml and config/sim.yaml document every key.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact {

// Study conditions (SPEC "Behaviour"): which attention-capture ladder a session runs.
enum class Condition { M1, M2, M3, M4 };
// Viewing situations of the target person relative to the robot (SPEC "Situation recognition").
enum class Situation { CFOV, NPFOV, FPFOV, OFOV, UNKNOWN };

std::string_view to_string(Condition c);
std::string_view to_string(Situation s);
std::optional<Condition> parse_condition(std::string_view s);
std::optional<Situation> parse_situation(std::string_view s);

struct SessionConfig {
  Condition condition = Condition::M4;
  std::string participant = "P00";
  std::string log_dir = "sessions";
  double duration_s = 120.0;  // paper §6.3: sessions of about 120 s
  double observe_s = 60.0;    // paper §6.3: the robot only tracks for the first 60 s
};

struct LoopConfig {
  double rate_hz = 30.0;            // paper §4.2: 30 frames/s
  int realtime_priority = 0;        // SCHED_FIFO priority for the loop thread; 0 = do not ask
  bool lock_memory = false;         // mlockall(MCL_CURRENT | MCL_FUTURE)
  double overrun_warn_interval_s = 5.0;  // at most one overrun warning per interval
};

struct QueueConfig {
  int scans = 8;          // laser-capture -> particle-filter
  int bodies = 16;        // particle-filter -> srm
  int heads = 64;         // camera-capture -> srm
  int ptu_commands = 16;  // loop -> ptu-driver
};

struct RecordConfig {
  int queue_capacity = 4096;      // records buffered between producers and the writer thread
  double fsync_interval_s = 1.0;  // each record is write()n at once; fdatasync at most this often
};

struct LoggingConfig {
  std::string level = "info";  // spdlog levels, "info" or "info,laser=debug"
  bool to_file = true;         // operator.log in the session folder
};

// Poses of the devices in the room frame (SPEC "Geometry").
struct FramesConfig {
  Pose2 laser{0.0, 0.0, 0.0};
  double laser_height_m = 1.2;              // shoulder height of a seated adult
  Pose2 camera{1.5, 0.0, kPi};              // person-facing camera, looking back at the person
  double camera_height_m = 1.2;
  Pose2 robot_head{1.5, 1.0, kPi};          // pan axis of the moving robot head, rest heading
  double robot_head_height_m = 1.2;
  Pose2 forehead_camera{0.0, 0.0, 0.0};     // relative to the robot head's pan frame
};

// The serial devices. A port of "none" disables the device (its thread idles; nothing is faked).
struct DeviceConfig {
  std::string port;
  int baud = 0;
};
struct DevicesConfig {
  DeviceConfig laser{"/dev/eyecontact-laser", 115200};  // URG-04LX; "tcp:HOST:PORT" for Ethernet
  DeviceConfig ptu{"/dev/eyecontact-ptu", 9600};        // PTU-D46 factory rate (PROTOCOLS B1)
  bool capture = true;  // laser.scip and ptu.log in the session folder
};

// BTM (paper §4.2): the ellipse body model and the particle filter. The rest of the tracker's
// parameters keep their defaults (include/eyecontact/tracking/body_tracker_params.hpp).
struct BodyConfig {
  double tracking_distance_m = 3.0;     // paper Table 1
  double shoulder_semi_axis_m = 0.23;   // half shoulder width of an adult
  double depth_semi_axis_m = 0.12;      // half chest depth
  double sigma_d_m = 0.03;              // α = exp(−d_max²/σ_d), σ_d = sigma_d_m²
  int particles = 300;
  int max_tracks = 2;                   // paper Table 1: two people
  int birth_scans = 3;
  int death_misses = 10;
  double max_turn_rate_rad_s = deg_to_rad(120.0);
};

struct SimConfig {
  std::uint64_t seed = 1;
  Situation situation = Situation::NPFOV;  // which painting group the participant attends to
  // Until the virtual participant lands: the seated person the laser emulator sees.
  Pose2 person{1.2, 0.0, kPi};
  double room_depth_m = 4.0;  // walls of the emulated room, centred on the laser's y
  double room_width_m = 5.0;
  double homing_s = 0.5;      // PTU emulator power-up homing time
};

struct Config {
  SessionConfig session;
  LoopConfig loop;
  QueueConfig queues;
  RecordConfig record;
  LoggingConfig logging;
  FramesConfig frames;
  DevicesConfig devices;
  BodyConfig body;
  SimConfig sim;
};

// One validation problem, located in the source file.
struct ConfigIssue {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string key;  // dotted path, e.g. "loop.rate_hz"
  std::string message;  // what is wrong and what is allowed
  std::string to_string() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

// Parses and validates YAML text. `source` names the file in messages. Throws ConfigError with
// every problem found (unknown keys, wrong types, out-of-range values, YAML syntax).
Config parse_config(std::string_view yaml_text, const std::string& source);
// Reads a file and parses it; a missing or unreadable file is a ConfigError too.
Config load_config_file(const std::string& path);
// Why `s` cannot be an id (participant, session) that becomes part of a folder name, or empty
// when it can: 1–64 letters, digits, '_', '-', '.'.
std::string check_identifier(std::string_view s);

// The effective configuration as YAML, with every key (what a session folder keeps).
std::string emit_config(const Config& config);

}  // namespace eyecontact
