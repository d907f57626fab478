#pragma once
// A session, in two halves around the choice of its world (runtime/rig.hpp):
//   prepare_session: config -> method -> session folder -> operator log -> config copy
//   run_session:     record writer -> pipeline threads -> real-time requests -> the 30 Hz loop
//                    -> orderly shutdown -> the summary
// eyecontactd (src/apps/launch.cpp) calls the first, picks a rig, then calls the second.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <variant>
#include <vector>
#include <string>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/behaviour/method_table.hpp"
#include "eyecontact/core/clock.hpp"

namespace eyecontact {

struct DaemonOptions {
  std::optional<std::string> config_path;  // none: the embedded default (sim or robot)
  // That config already read and parsed, by a caller that starts many sessions from it
  // (eyecontact study, before its forks): used instead of parsing it again. Null: parse it.
  std::shared_ptr<const Config> parsed_config;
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
  std::optional<std::string> console;     // --console [ADDR:]PORT: console.bind
};

// Loads the config named by the options (or the embedded one) and applies the flag overrides.
// Throws ConfigError.
Config effective_config(const DaemonOptions& options, std::string* source_name = nullptr);

// What prepare_session made: the session's config, method and folder, the operator log open.
struct SessionSetup {
  Config config;
  std::string source;      // where the config came from (a path or an embedded name)
  std::string config_sha;  // sha256 of the effective config (config.yaml)
  MethodSpec method;       // the study condition's ladder
  std::string id;          // the session id (the folder's name)
  std::filesystem::path folder;
  Nanos wall_start{0};     // wall clock at the start (UTC)
};

// Steps 1–3: the config (refused with kExitConfig), the session folder (kExitCantCreate), the
// operator log and the config copy. Returns the exit code instead when the daemon must stop
// here (an error, or --check-config: kExitOk after printing the config).
std::variant<SessionSetup, int> prepare_session(const DaemonOptions& options);

// OpenCV's own thread pool off (cv::setNumThreads(1)), once per process.
void single_threaded_opencv();

// For a process that forks many fast sessions (`eyecontact study`), before the first fork: what
// every session would otherwise do first, done once and inherited by the children — OpenCV's
// thread pool off, espeak-ng started with output.speech's voice and its text synthesised
// (output/speaker.hpp: prepare_speech). The sessions' records and WAV files are the same.
void prepare_forked_sessions(const Config& config);

// A rig could not be made (a busy port, a missing model, a pty): logged, printed, kExitCantCreate.
int refuse_devices(const std::string& why);

class Rig;
struct RunMode;
// Steps 4–8 on `rig`, as `mode` says; returns the process exit code.
int run_session(const SessionSetup& setup, Rig& rig, const RunMode& mode);

}  // namespace eyecontact
