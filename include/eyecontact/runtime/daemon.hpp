#pragma once
// The daemon's wiring: config -> session folder -> logging -> record writer -> pipeline threads
// -> real-time requests -> the 30 Hz loop -> orderly shutdown. Everything eyecontactd does
// after parsing its command line.

#include <cstdint>
#include <optional>
#include <vector>
#include <string>

#include "eyecontact/core/config.hpp"
#include "eyecontact/sim/fault_plan.hpp"

namespace eyecontact {

// Exit codes (documented in docs/daemon.md, eyecontactd(8) and --help).
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 2,           // bad flag or flag value
  kExitSoftware = 70,       // internal error
  kExitCantCreate = 73,     // session folder or record cannot be created
  kExitIoError = 74,        // the session ran but records were lost
  kExitConfig = 78,         // config file invalid
};

struct DaemonOptions {
  std::optional<std::string> config_path;  // none: the embedded default (sim or robot)
  bool sim = false;
  bool fast = false;
  bool check_config = false;
  std::optional<Condition> condition;
  std::optional<std::string> participant;
  std::optional<std::string> session_id;
  std::optional<std::string> log_dir;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<Situation> situation;
  std::string log_levels;  // --log-level
  std::optional<bool> capture;  // devices.capture (the study runner turns the captures off)
  // Device overrides for one run (not with --sim, whose devices are emulated):
  std::optional<std::string> laser_port;  // --laser-port: devices.laser.port (a path or none)
  std::optional<std::string> ptu_port;    // --ptu-port: devices.ptu.port (a path or none)
  std::optional<std::string> camera;      // --camera: vision.camera.device, vision.source camera;
                                          //   "none": vision.source none (no head input)
  std::optional<int> head_udp_port;       // --head-udp: vision.source udp on vision.udp.port
  // --sim-fault (real-time --sim only): device faults the emulators carry out.
  std::vector<sim::PlannedFault> sim_faults;
};

// Loads the config named by the options (or the embedded one) and applies the flag overrides.
// Throws ConfigError.
Config effective_config(const DaemonOptions& options, std::string* source_name = nullptr);

// Runs one session; returns the process exit code.
int run_daemon(const DaemonOptions& options);

}  // namespace eyecontact
