// `eyecontact emulate ptu --link PATH …`: a PTU-D46 on a pseudo-terminal (PtuEmulator), for
// working on the robot software without the robot. Runs until SIGINT/SIGTERM; the symlink is
// removed on exit.

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/ptu/emulator.hpp"
#include "registry.hpp"

namespace {

struct EmulatePtuFlags {
  std::string link;
  bool banner = false;
  double homing_s = 0.0;
  double garbage_prob = 0.0;
  double drop_byte_prob = 0.0;
  std::optional<double> silence_after_s;
  double silence_for_s = 1.0;
  std::optional<double> unplug_after_s;
  double replug_after_s = 1.0;
  std::uint64_t seed = 1;
  std::string step_mode = "half";
  std::optional<std::int32_t> upper_speed_pos_s;
};

int run_emulate_ptu(const EmulatePtuFlags& f) {
  using eyecontact::from_seconds;
  eyecontact::ptu::PtuEmulatorOptions o;
  o.link_path = f.link;
  const auto mode =
      f.step_mode == "full" ? eyecontact::ptu::StepMode::kFull : eyecontact::ptu::StepMode::kHalf;
  o.params.pan = eyecontact::ptu::d46_17_axis(eyecontact::ptu::Axis::kPan, mode);
  o.params.tilt = eyecontact::ptu::d46_17_axis(eyecontact::ptu::Axis::kTilt, mode);
  if (f.upper_speed_pos_s) {
    // A unit whose speed bound is lower (another model or gearing): PU as found and its ceiling.
    for (auto* axis : {&o.params.pan, &o.params.tilt}) {
      axis->upper_speed_pos_s = axis->speed_ceiling_pos_s = *f.upper_speed_pos_s;
      axis->base_speed_pos_s = std::min(axis->base_speed_pos_s, *f.upper_speed_pos_s);
      axis->speed_pos_s = std::min(axis->speed_pos_s, *f.upper_speed_pos_s);
      axis->lower_speed_pos_s = std::min(axis->lower_speed_pos_s, *f.upper_speed_pos_s);
    }
  }
  o.params.power_up_banner = f.banner;
  o.params.power_up_homing = from_seconds(f.homing_s);
  o.faults.seed = f.seed;
  o.faults.garbage_line_probability = f.garbage_prob;
  o.faults.drop_byte_probability = f.drop_byte_prob;
  if (f.silence_after_s) o.silence_after = from_seconds(*f.silence_after_s);
  o.silence_for = from_seconds(f.silence_for_s);
  if (f.unplug_after_s) o.unplug_after = from_seconds(*f.unplug_after_s);
  o.replug_after = from_seconds(f.replug_after_s);

  const eyecontact::apps::StopSignals stop_signals;

  eyecontact::SteadyClock clock;
  try {
    eyecontact::ptu::PtuEmulator emu(o, clock);
    std::cout << "PTU-D46 emulator: " << emu.link_path() << " -> " << emu.slave_path()
              << " (Ctrl-C to stop)" << std::endl;
    while (!stop_signals.stopped()) clock.sleep_until(clock.now() + std::chrono::milliseconds(50));
    std::cout << "PTU-D46 emulator: stopping, removing " << emu.link_path() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "eyecontact emulate ptu: " << e.what() << "\n";
    return eyecontact::kExitFailure;
  }
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_emulate_ptu) {
  auto* cmd = eyecontact::apps::group(root, "emulate", "run a device emulator on a pty")
                  ->add_subcommand("ptu", "emulate a PTU-D46 pan-tilt unit on a pseudo-terminal");
  static EmulatePtuFlags f;
  cmd->add_option("--link", f.link, "path of the symlink to create (e.g. /tmp/ptu)")->required();
  cmd->add_flag("--banner", f.banner, "print a FLIR-style power-up banner");
  cmd->add_option("--homing-s", f.homing_s,
                  "power-up homing time in s; input meanwhile is dropped (see below)")
      ->check(CLI::Range(0.0, 600.0));
  cmd->footer(
      "While the unit homes (the power-up calibration of --homing-s, or the `R` reset, 10 s)\n"
      "it does not answer, and every byte the host sends meanwhile is dropped as it arrives:\n"
      "not echoed, not answered, never run afterwards. The rest of the line holding `R` is\n"
      "dropped too; `R` ends with `!T!T!P!P*`. A command cut by the end of homing loses its\n"
      "head (the tail is read on its own). This is the emulator's choice: the manual says\n"
      "only that the unit does not answer while it homes (docs/protocols.md B7, B9).");
  cmd->add_option("--garbage-prob", f.garbage_prob, "probability of a junk line before a reply")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--drop-byte-prob", f.drop_byte_prob, "probability that an output byte is lost")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--silence-after", f.silence_after_s, "go silent after S seconds")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--silence-for", f.silence_for_s, "stay silent for S seconds (default 1)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--unplug-after", f.unplug_after_s, "remove the device after S seconds")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--replug-after", f.replug_after_s,
                  "plug it back S seconds after the unplug (default 1)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--seed", f.seed, "seed of the fault generator");
  cmd->add_option("--step-mode", f.step_mode,
                  "step mode of the emulated PTU-D46-17: half (factory: 185.1428\"/position, up to "
                  "149 deg/s) or full (370.2857\"/position, up to 298 deg/s)")
      ->check(CLI::IsMember({"half", "full"}));
  cmd->add_option("--upper-speed-pos-s", f.upper_speed_pos_s,
                  "the unit's upper speed bound PU and its ceiling, positions/s (factory 2902)")
      ->check(CLI::Range(1, 100000));
  cmd->callback([&ctx] { ctx.exit_code = run_emulate_ptu(f); });
}
