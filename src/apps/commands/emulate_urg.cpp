// `eyecontact emulate urg --link PATH …`: a Hokuyo URG-04LX on a pseudo-terminal (docs/protocols.md
// A10), for running the daemon, `probe laser` or a test without the robot. It sees a rectangular
// room and the ellipses given on the command line or in a scene file, and injects the faults the
// field reports (Part C): SCIP 1.1 boot, bad sums, dropped bytes, garbage, silence, unplug, the
// VV reply with an extra line.

#include <signal.h>

#include <atomic>
#include <iostream>
#include <optional>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "registry.hpp"

namespace {

struct EmulateUrgOptions {
  std::string link;
  std::string scene_file;
  std::vector<std::string> ellipses;
  bool boot_scip1 = false, boot_scip2 = false;
  int bad_sum_every = 0;
  bool vv_extra_line = false;
  double bad_sum_prob = 0.0, drop_byte_prob = 0.0, garbage_prob = 0.0;
  double silence_after = -1.0, silence_for = 0.0;
  double unplug_after = -1.0, replug_after = -1.0;
  std::uint64_t seed = 1;
  double noise = 0.5;
  std::uint32_t boot_timer_ms = 0;
};

int run_emulate_urg(const EmulateUrgOptions& o) {
  using namespace eyecontact;
  scip::RoomSceneConfig scene_cfg;
  if (!o.scene_file.empty()) {
    try {
      scene_cfg = scip::load_scene_file(o.scene_file);
    } catch (const std::exception& e) {
      std::cerr << "eyecontact emulate urg: " << e.what() << "\n";
      return eyecontact::kExitFailure;
    }
  }
  for (const std::string& text : o.ellipses) {
    std::string error;
    const auto e = scip::parse_ellipse(text, &error);
    if (!e) {
      std::cerr << "eyecontact emulate urg: --ellipse " << error << "\n";
      return eyecontact::kExitUsage;
    }
    scene_cfg.ellipses.push_back(*e);
  }
  if (o.silence_after >= 0.0 && !(o.silence_for > 0.0)) {
    std::cerr << "eyecontact emulate urg: --silence-after needs --silence-for S > 0\n";
    return eyecontact::kExitUsage;
  }
  scene_cfg.range_noise_scale = o.noise;
  scene_cfg.noise_seed = o.seed;
  scip::RoomScene scene(scene_cfg);

  scip::UrgEmulatorConfig cfg;
  cfg.link_path = o.link;
  cfg.model.boot_in_scip2 = o.boot_scip2;  // the URG-04LX boots in SCIP 1.1 (A5)
  cfg.model.seed = o.seed;
  cfg.model.boot_timer_ms = o.boot_timer_ms;
  cfg.faults.bad_scan_sum_every_nth = o.bad_sum_every;
  cfg.faults.vv_extra_line = o.vv_extra_line;
  cfg.faults.bad_data_sum_probability = o.bad_sum_prob;
  cfg.faults.drop_byte_probability = o.drop_byte_prob;
  cfg.faults.garbage_probability = o.garbage_prob;
  cfg.silence_after_s = o.silence_after;
  cfg.silence_for_s = o.silence_for;
  cfg.unplug_after_s = o.unplug_after;
  cfg.replug_after_s = o.replug_after;

  // Before the link exists: a stop signal from now on ends the loop, and the destructor removes
  // the link (SIGINT, SIGTERM, SIGHUP never leave it behind).
  const eyecontact::apps::StopSignals stop_signals;
  SteadyClock clock;
  std::optional<scip::UrgEmulator> emulator;
  try {
    emulator.emplace(cfg, scene, clock);
  } catch (const std::exception& e) {
    // Includes a link that a running emulator owns (PtyDevice): refused, named, left alone.
    std::cerr << "eyecontact emulate urg: cannot create the pty at " << o.link << ": " << e.what()
              << "\n";
    return eyecontact::kExitFailure;
  }

  std::cout << "URG-04LX emulator on " << o.link << " -> " << emulator->slave_path()
            << " (boots in " << (o.boot_scip2 ? "SCIP 2.0" : "SCIP 1.1") << ", "
            << scene_cfg.ellipses.size() << " ellipse(s), seed " << o.seed
            << "); Ctrl-C to stop" << std::endl;
  emulator->run(stop_signals.flag());
  const auto s = emulator->stats();
  emulator.reset();  // removes the symlink (PtyDevice::unplug)
  std::cerr << "emulate urg: " << s.model.requests << " requests, " << s.model.scan_blocks
            << " scan blocks, " << s.bytes_written << " bytes sent\n";
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_emulate_urg) {
  auto* cmd =
      eyecontact::apps::group(root, "emulate", "run a device emulator on a pseudo-terminal")
          ->add_subcommand("urg", "a Hokuyo URG-04LX on a pty symlinked at --link; boots in SCIP "
                                  "1.1 as the real unit does (a host sends SCIP2.0 to switch)");
  static EmulateUrgOptions o;
  cmd->add_option("--link", o.link, "path of the symlink to the pty (e.g. /tmp/laser)")
      ->required();
  cmd->add_option("--scene", o.scene_file,
                  "YAML scene: room {width_m, depth_m, laser_to_back_wall_m}, "
                  "ellipses [{x_m, y_m, theta_deg, a_m, b_m}]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--ellipse", o.ellipses, "a body: x_m,y_m,theta_deg,a_m,b_m (repeatable)");
  auto* s1 = cmd->add_flag("--boot-scip1", o.boot_scip1,
                           "boot in SCIP 1.1 (default, as the URG-04LX does)");
  auto* s2 = cmd->add_flag("--boot-scip2", o.boot_scip2, "boot in SCIP 2.0");
  s1->excludes(s2);
  cmd->add_option("--bad-sum-every", o.bad_sum_every,
                  "wrong sum on every Nth scan reply (GD/GS and MD/MS counted together)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--bad-sum-prob", o.bad_sum_prob,
                  "wrong sum per data line of a scan reply, probability")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--drop-byte-prob", o.drop_byte_prob, "drop each output byte, probability")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--garbage-prob", o.garbage_prob, "a noise line before a reply, probability")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--vv-extra-line", o.vv_extra_line,
                "firmware quirk: one line too many in the VV reply (after SERI)");
  cmd->add_option("--silence-after", o.silence_after, "go silent after S seconds")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--silence-for", o.silence_for, "stay silent for S seconds")
      ->check(CLI::NonNegativeNumber);
  auto* up = cmd->add_option("--unplug-after", o.unplug_after, "remove the device after S seconds")
                 ->check(CLI::NonNegativeNumber);
  cmd->add_option("--replug-after", o.replug_after, "plug it back S seconds after the unplug")
      ->check(CLI::NonNegativeNumber)
      ->needs(up);
  cmd->add_option("--boot-timer-ms", o.boot_timer_ms,
                  "sensor timer at boot (e.g. 16777000 to see the 24-bit wrap)")
      ->check(CLI::Range(0u, 0xFFFFFFu));
  cmd->add_option("--seed", o.seed, "fault and range-noise random seed");
  cmd->add_option("--noise", o.noise,
                  "range noise sigma, as a fraction of the datasheet accuracy (10 mm to 1 m, 1 % beyond); 0 = exact")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->callback([&ctx] { ctx.exit_code = run_emulate_urg(o); });
}
