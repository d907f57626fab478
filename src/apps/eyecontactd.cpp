// eyecontactd: the eye-contact daemon. Parses the command line and hands over to
// apps::run_daemon() (launch.hpp), which picks the rig.

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/version.hpp"
#include "eyecontact/runtime/daemon.hpp"
#include "cli_support.hpp"
#include "launch.hpp"
#if EYECONTACT_SIM
#include "eyecontact/sim/fault_plan.hpp"
#endif

namespace {

std::string identifier_check(const std::string& s) { return eyecontact::check_identifier(s); }
std::string port_check(const std::string& s) { return eyecontact::check_device_port(s); }
std::string sim_fault_check(const std::string& s) {
#if EYECONTACT_SIM
  std::string error;
  if (!eyecontact::sim::parse_planned_fault(s, &error)) return error;
  return {};
#else
  (void)s;
  return "this eyecontactd is built for the robot only (EYECONTACT_SIM=OFF)";
#endif
}
std::string camera_check(const std::string& s) {
  if (s.empty()) return "must not be empty";
  if (s.front() == '-') return "a device or file, not an option (a file named -x is ./-x)";
  return {};
}

constexpr const char* kFooter = R"(
Exit codes: 0 ok; 2 bad command line; 70 internal error; 73 the session folder or record
cannot be created; 74 the session ran but records were lost; 78 invalid configuration.

Examples:
  eyecontactd --sim                                 one simulated session on the embedded config
  eyecontactd --sim --fast --seed 7 --situation OFOV   as fast as the CPU allows
  eyecontactd --condition M2 --participant P07      a study session on the robot
  eyecontactd --config my.yaml --check-config       validate a config and print the result
  eyecontactd --ptu-port none --camera none         a robot session with the laser only
  eyecontactd --head-udp 5005 --laser-port /dev/ttyACM0   head poses from another tracker
  eyecontactd --sim --console 8080                  watch it in a browser (URL on stderr)
  eyecontactd --sim --camera rendered               the robot's own vision code on rendered
                                                    frames of the virtual participant
  eyecontactd --sim --sim-fault laser:unplug@70+2 --sim-fault ptu:silence@80+3
                                                    rehearse device faults in simulation

Device flags (--laser-port, --ptu-port, --camera, --head-udp) override the config for this run
and are not allowed with --sim, whose devices are emulated (except --camera rendered or model:
the simulated lab's cameras, sim.camera). A device set to none is disabled: its thread idles and
nothing is faked.)";

}  // namespace

int main(int argc, char** argv) {
  using eyecontact::DaemonOptions;
  DaemonOptions o;
  CLI::App app{
      "eyecontactd — makes eye contact with a person proactively: tracks body (laser) and head\n"
      "(camera), recognises the viewing situation and runs the study condition's attention\n"
      "ladder (M1-M4). Writes one session folder per run.",
      "eyecontactd"};
  app.set_version_flag("--version", std::string("eyecontactd ") + std::string(eyecontact::kVersion));
  app.footer(kFooter);
  app.get_formatter()->column_width(34);

  std::string config, condition, participant, session, log_dir, situation, log_level;
  std::string laser_port, ptu_port, camera;
  int head_udp = 0;
  double duration = 0;
  std::uint64_t seed = 0;
  app.add_option("--config", config,
                 "YAML config file (default: the embedded config/sim.yaml with --sim, else "
                 "config/eyecontact.yaml)")
      ->type_name("FILE");
  app.add_option("--condition", condition, "study condition (method ladder)")
      ->check(CLI::IsMember({"M1", "M2", "M3", "M4"}))
      ->type_name("M1|M2|M3|M4");
  app.add_option("--participant", participant, "participant id")
      ->check(CLI::Validator(identifier_check, "ID"));
  app.add_option("--session", session, "session id (default: UTC time-participant-condition)")
      ->check(CLI::Validator(identifier_check, "ID"));
  app.add_option("--log-dir", log_dir, "folder for session folders")->type_name("DIR");
  app.add_option("--duration", duration, "session length in seconds")
      ->check(CLI::Range(0.1, 86400.0))
      ->type_name("SECONDS");
  auto* sim = app.add_flag("--sim", o.sim, "run against emulated devices and a virtual participant");
  auto* fast = app.add_flag("--fast", o.fast,
                            "with --sim: lockstep on a virtual clock, as fast as possible")
                   ->needs(sim);
  std::vector<std::string> sim_faults;
  app.add_option("--sim-fault", sim_faults,
                 "with --sim (real time): an emulated device fault, DEVICE:KIND@START[+SECONDS] "
                 "(laser|ptu, unplug|silence|garbage; e.g. laser:unplug@30+2); repeatable")
      ->check(CLI::Validator(sim_fault_check, ""))
      ->type_name("SPEC")
      ->needs(sim)
      ->excludes(fast);
  app.add_option("--seed", seed, "random seed (simulation, particle filter)")->type_name("N");
  app.add_option("--situation", situation, "with --sim: what the virtual participant attends to")
      ->check(CLI::IsMember({"CFOV", "NPFOV", "FPFOV", "OFOV"}))
      ->type_name("CFOV|NPFOV|FPFOV|OFOV")
      ->needs(sim);
  app.add_flag("--check-config", o.check_config,
               "validate the config, print the effective config and exit (0 ok, 78 invalid)");
  app.add_option("--log-level", log_level,
                 "operator log levels, e.g. debug or info,laser=debug (overrides SPDLOG_LEVEL)")
      ->check(CLI::Validator(
          [](const std::string& s) { return eyecontact::logging::check_levels(s); }, "LEVELS"));

  // Devices for one run. The values are checked as the config reader checks devices.* and
  // vision.*; a bad one is a bad command line (exit 2).
  app.add_option("--laser-port", laser_port,
                 "laser port for this run (devices.laser.port): a device path, tcp:HOST:PORT, or "
                 "none (laser disabled)")
      ->check(CLI::Validator(port_check, ""))
      ->type_name("PATH|none")
      ->excludes(sim);
  app.add_option("--ptu-port", ptu_port,
                 "PTU port for this run (devices.ptu.port): a device path or none (head does not "
                 "move)")
      ->check(CLI::Validator(port_check, ""))
      ->type_name("PATH|none")
      ->excludes(sim);
  auto* camera_opt = app.add_option("--camera", camera,
                                    "head input from this camera (vision.camera.device, "
                                    "vision.source camera): V4L2 device, index, video file; none: "
                                    "no head input (vision.source none). With --sim: rendered "
                                    "(sim.camera: the participant's head drawn each frame, the "
                                    "real HDTM and FDM on the images) or model (pose-level)")
                         ->check(CLI::Validator(camera_check, ""))
                         ->type_name("DEVICE|FILE|none|rendered");
  app.add_option("--head-udp", head_udp,
                 "head input from UDP datagrams on this port (vision.source udp, vision.udp.port)")
      ->check(CLI::Range(1, 65535))
      ->type_name("PORT")
      ->excludes(sim)
      ->excludes(camera_opt);

  std::string console;
  app.add_option("--console", console,
                 "serve the operator console on [ADDR:]PORT (console.bind; 127.0.0.1 unless "
                 "ADDR is given; PORT 0: any free port); its URL with the access token goes to "
                 "stderr and <session>/console.url")
      ->check(CLI::Validator(
          [](const std::string& s) {
            if (s == "none") return std::string{};
            return eyecontact::parse_console_bind(s) ? std::string{}
                                                     : eyecontact::check_console_bind(s);
          },
          ""))
      ->type_name("[ADDR:]PORT")
      ->excludes(fast);

  if (const int code = eyecontact::apps::parse_command_line(app, argc, argv); code >= 0)
    return code;

  if (!config.empty()) o.config_path = config;
  if (!condition.empty()) o.condition = eyecontact::parse_condition(condition);
  if (!participant.empty()) o.participant = participant;
  if (!session.empty()) o.session_id = session;
  if (!log_dir.empty()) o.log_dir = log_dir;
  if (app.count("--duration")) o.duration_s = duration;
  if (app.count("--seed")) o.seed = seed;
  if (!situation.empty()) o.situation = eyecontact::parse_situation(situation);
  o.log_levels = log_level;
  if (app.count("--laser-port")) o.laser_port = laser_port;
  if (app.count("--ptu-port")) o.ptu_port = ptu_port;
  if (app.count("--camera")) o.camera = camera;
  if (o.sim && o.camera && *o.camera != "rendered" && *o.camera != "model") {
    std::cerr << "eyecontactd: --camera " << *o.camera
              << ": with --sim the camera is the simulated lab's: rendered or model\n"
                 "Try 'eyecontactd --help' for usage.\n";
    return eyecontact::kExitUsage;
  }
  if (app.count("--head-udp")) o.head_udp_port = head_udp;
  if (app.count("--console")) o.console = console;

  try {
    return eyecontact::apps::run_daemon(o, sim_faults);
  } catch (const std::exception& e) {
    std::cerr << "eyecontactd: internal error: " << e.what() << "\n";
    return eyecontact::kExitSoftware;
  }
}
