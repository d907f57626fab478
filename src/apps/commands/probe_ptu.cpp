// `eyecontact probe ptu --port PATH [--baud N] [--pan DEG] [--tilt DEG] [--json]`: brings a
// PTU-D46 up the way the daemon does (PtuDriver), prints what it says about itself (firmware,
// resolution, limits, position) and optionally moves it. A target outside the unit's limits is
// refused before anything is sent (the PTU is never commanded outside its limits). Like the daemon, the probe owns the port
// while it runs (SerialLink's lock): a port another process owns is refused at once (exit 1).

#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "registry.hpp"

namespace {

// B1: the PTU-D46 host port defaults to 9600 baud.
constexpr unsigned kPtuDefaultBaud = 9600;

struct ProbePtuFlags {
  std::string port;
  unsigned baud = kPtuDefaultBaud;
  std::optional<double> pan_deg;
  std::optional<double> tilt_deg;
  double speed_deg_s = 30.0;
  double startup_timeout_s = 40.0;
  std::string capture;
  bool json = false;
};

int run_probe_ptu(const ProbePtuFlags& f) {
  using namespace eyecontact;
  SteadyClock clock;
  ptu::PtuDriverOptions options;
  options.startup_timeout = from_seconds(f.startup_timeout_s);
  options.capture_path = f.capture;
  ptu::PtuDriver driver(serial::make_serial_link(f.port, f.baud), clock, options);

  nlohmann::json j;
  const auto fail = [&](const std::string& message) {
    if (f.json) {
      j["error"] = message;
      std::cout << j.dump() << std::endl;
    }
    std::cerr << "eyecontact probe ptu: " << message << "\n";
    return eyecontact::kExitFailure;
  };
  if (!driver.start()) {
    // One owner per port: a probe never talks through a port a daemon is using.
    if (driver.stats().busy > 0)
      return fail(driver.last_error() + "; not probing a port that another program uses");
    return fail(fmt::format("no PTU-D46 answered on {} within {:.0f} s ({})", f.port,
                            f.startup_timeout_s,
                            driver.last_error().empty() ? "no proper answer" : driver.last_error()));
  }
  const ptu::PtuUnitInfo& u = driver.unit();
  const auto describe = [&] {
    const PtuState& s = driver.state();
    j["firmware"] = u.firmware;
    j["pan_resolution_arcsec"] = u.pan_resolution_arcsec;
    j["tilt_resolution_arcsec"] = u.tilt_resolution_arcsec;
    j["pan_limits_deg"] = {rad_to_deg(u.pan_min_rad()), rad_to_deg(u.pan_max_rad())};
    j["tilt_limits_deg"] = {rad_to_deg(u.tilt_min_rad()), rad_to_deg(u.tilt_max_rad())};
    j["pan_speed_limits_deg_s"] = {rad_to_deg(u.scale.pan.to_rad(u.pan_lower_speed_pos_s)),
                                   rad_to_deg(u.scale.pan.to_rad(u.pan_upper_speed_pos_s))};
    j["tilt_speed_limits_deg_s"] = {rad_to_deg(u.scale.tilt.to_rad(u.tilt_lower_speed_pos_s)),
                                    rad_to_deg(u.scale.tilt.to_rad(u.tilt_upper_speed_pos_s))};
    // Base speed (PB/TB) and ramp (PA/TA): with the speed bound they decide what HT/HS reach.
    j["pan_base_speed_deg_s"] = rad_to_deg(u.scale.pan.to_rad(u.pan_base_speed_pos_s));
    j["tilt_base_speed_deg_s"] = rad_to_deg(u.scale.tilt.to_rad(u.tilt_base_speed_pos_s));
    j["pan_accel_deg_s2"] = rad_to_deg(u.scale.pan.to_rad(u.pan_accel_pos_s2));
    j["tilt_accel_deg_s2"] = rad_to_deg(u.scale.tilt.to_rad(u.tilt_accel_pos_s2));
    j["pan_deg"] = rad_to_deg(s.pan_rad);
    j["tilt_deg"] = rad_to_deg(s.tilt_rad);
  };
  describe();

  if (f.pan_deg || f.tilt_deg) {
    const double pan_rad = f.pan_deg ? deg_to_rad(*f.pan_deg) : driver.state().pan_rad;
    const double tilt_rad = f.tilt_deg ? deg_to_rad(*f.tilt_deg) : driver.state().tilt_rad;
    const std::int32_t pan_pos = u.scale.pan.to_pos(pan_rad);
    const std::int32_t tilt_pos = u.scale.tilt.to_pos(tilt_rad);
    // Refuse rather than clamp: an operator typing a target wants to know it cannot be reached.
    if (pan_pos < u.pan_min_pos || pan_pos > u.pan_max_pos) {
      return fail(fmt::format("pan {:.2f} deg is outside the unit's limits [{:.2f}, {:.2f}] deg; "
                              "nothing sent",
                              rad_to_deg(pan_rad), rad_to_deg(u.pan_min_rad()),
                              rad_to_deg(u.pan_max_rad())));
    }
    if (tilt_pos < u.tilt_min_pos || tilt_pos > u.tilt_max_pos) {
      return fail(fmt::format("tilt {:.2f} deg is outside the unit's limits [{:.2f}, {:.2f}] deg; "
                              "nothing sent",
                              rad_to_deg(tilt_rad), rad_to_deg(u.tilt_min_rad()),
                              rad_to_deg(u.tilt_max_rad())));
    }
    PtuCommand cmd;
    cmd.kind = PtuCommand::Kind::kMoveTo;
    cmd.seq = 1;
    cmd.pan_rad = pan_rad;
    cmd.tilt_rad = tilt_rad;
    cmd.speed_rad_s = deg_to_rad(f.speed_deg_s);
    driver.command(cmd);
    if (driver.state().last_seq != cmd.seq) return fail("the unit did not accept the move");
    // Wait for the feedback to reach the target: the move time at the slowest speed the unit
    // allows, plus margin for acceleration.
    const double dist_rad = std::max(std::abs(pan_rad - driver.state().pan_rad),
                                     std::abs(tilt_rad - driver.state().tilt_rad));
    const Nanos deadline = clock.now() + from_seconds(dist_rad / cmd.speed_rad_s * 2.0 + 5.0);
    PtuState s;
    bool reached = false;
    while (clock.now() < deadline) {
      driver.poll(s, std::chrono::milliseconds(100));
      if (s.connected && !s.moving && u.scale.pan.to_pos(s.pan_rad) == pan_pos &&
          u.scale.tilt.to_pos(s.tilt_rad) == tilt_pos) {
        reached = true;
        break;
      }
    }
    describe();
    j["moved"] = reached;
    if (!reached) return fail("the unit did not reach the target in time");
  }

  if (f.json) {
    std::cout << j.dump() << std::endl;
  } else {
    std::cout << "firmware: " << u.firmware << "\n"
              << fmt::format("pan:  {:.4f} arcsec/pos, limits [{:.2f}, {:.2f}] deg, speed [{:.1f}, "
                             "{:.1f}] deg/s, position {:.2f} deg\n",
                             u.pan_resolution_arcsec, rad_to_deg(u.pan_min_rad()),
                             rad_to_deg(u.pan_max_rad()),
                             j["pan_speed_limits_deg_s"][0].get<double>(),
                             j["pan_speed_limits_deg_s"][1].get<double>(),
                             j["pan_deg"].get<double>())
              << fmt::format("tilt: {:.4f} arcsec/pos, limits [{:.2f}, {:.2f}] deg, speed [{:.1f}, "
                             "{:.1f}] deg/s, position {:.2f} deg\n",
                             u.tilt_resolution_arcsec, rad_to_deg(u.tilt_min_rad()),
                             rad_to_deg(u.tilt_max_rad()),
                             j["tilt_speed_limits_deg_s"][0].get<double>(),
                             j["tilt_speed_limits_deg_s"][1].get<double>(),
                             j["tilt_deg"].get<double>());
  }
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_probe_ptu) {
  auto* cmd = eyecontact::apps::group(root, "probe", "talk to a device")
                  ->add_subcommand("ptu", "bring up a PTU-D46, print firmware, resolution, "
                                          "limits and position; optionally move it");
  static ProbePtuFlags f;
  cmd->add_option("--port", f.port, "serial port of the PTU (e.g. /dev/ptu)")->required();
  cmd->add_option("--baud", f.baud, "bit rate (default 9600, the unit's power-up rate)")
      ->check(CLI::IsMember({600u, 1200u, 2400u, 4800u, 9600u, 19200u, 38400u, 57600u, 115200u}));
  cmd->add_option("--pan", f.pan_deg, "move pan to DEG (positive = left); refused outside limits");
  cmd->add_option("--tilt", f.tilt_deg, "move tilt to DEG (positive = up); refused outside limits");
  cmd->add_option("--speed", f.speed_deg_s, "move speed in deg/s (default 30; clamped to the unit)")
      ->check(CLI::Range(0.1, 1000.0));
  cmd->add_option("--startup-timeout", f.startup_timeout_s,
                  "seconds to wait for a unit still homing (default 40)")
      ->check(CLI::Range(0.1, 600.0));
  cmd->add_option("--capture", f.capture, "append the PTU dialogue to this file (ptu.log format)");
  cmd->add_flag("--json", f.json, "print one JSON object instead of text");
  cmd->callback([&ctx] { ctx.exit_code = run_probe_ptu(f); });
}
