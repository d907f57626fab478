// `eyecontact probe laser --port PATH | --tcp HOST:PORT [--scans N] [--json]`: brings a URG-04LX
// up with the daemon's own driver (UrgDriver) and prints what it says about itself (PP, VV, II)
// and N scans. Exit 0 ok, 1 the device failed or its port is owned by another process (a running
// eyecontactd: the probe takes the port's lock like the daemon, SerialLink), 2 bad flags (see
// `eyecontact --help`).

#include <algorithm>
#include <charconv>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/serial/link.hpp"
#include "registry.hpp"

namespace {

struct ProbeLaserOptions {
  std::string port;
  unsigned baud = 19200;
  std::string tcp;
  int scans = 1;
  bool json = false;
  double timeout_s = 3.0;
  std::string capture;
  bool no_tm = false;
};

nlohmann::json errors_json(const eyecontact::scip::UrgDriver::Stats& s) {
  return {{"dropped_bad_sum", s.dropped_bad_sum},
          {"dropped_bad_status", s.dropped_bad_status},
          {"dropped_malformed", s.dropped_malformed},
          {"unexpected_replies", s.unexpected_replies},
          {"bad_sum_lines", s.bad_sum_lines},
          {"bad_status_lines", s.bad_status_lines},
          {"garbage_lines", s.garbage_lines},
          {"overlong", s.overlong},
          {"discarded_bytes", s.discarded_bytes},
          {"sum_warnings", s.sum_warnings},
          {"hardware_errors", s.hardware_errors},
          {"link_closed", s.link_closed},
          {"link_errors", s.link_errors},
          {"open_failures", s.open_failures},
          {"busy", s.busy},
          {"connect_failures", s.connect_failures},
          {"silences", s.silences},
          {"reconnects", s.reconnects},
          {"clock_outliers", s.clock_outliers},
          {"clock_recalibrations", s.clock_recalibrations}};
}

int run_probe_laser(const ProbeLaserOptions& o) {
  using namespace eyecontact;
  if (o.port.empty() == o.tcp.empty()) {
    std::cerr << "eyecontact probe laser: give exactly one of --port PATH or --tcp HOST:PORT\n";
    return eyecontact::kExitUsage;
  }
  std::unique_ptr<serial::Link> link;
  std::string where;
  scip::UrgDriverConfig cfg;
  if (!o.tcp.empty()) {
    const auto colon = o.tcp.rfind(':');
    unsigned port = 0;
    const char* b = o.tcp.data() + (colon == std::string::npos ? 0 : colon + 1);
    const char* e = o.tcp.data() + o.tcp.size();
    const auto r = std::from_chars(b, e, port);
    if (colon == std::string::npos || colon == 0 || r.ec != std::errc{} || r.ptr != e ||
        port == 0 || port > 65535) {
      std::cerr << "eyecontact probe laser: --tcp wants HOST:PORT, got '" << o.tcp << "'\n";
      return eyecontact::kExitUsage;
    }
    link = serial::make_tcp_link(o.tcp.substr(0, colon), static_cast<unsigned short>(port));
    where = o.tcp;
  } else {
    link = serial::make_serial_link(o.port, o.baud);
    where = o.port;
    // urg_c's order: the requested rate first, then 19200, 38400, 115200 (A1).
    cfg.bit_rates = {o.baud};
    for (unsigned r : {19200u, 38400u, 115200u})
      if (r != o.baud) cfg.bit_rates.push_back(r);
  }
  cfg.reconnect = false;
  cfg.calibrate_clock = !o.no_tm;
  cfg.capture_path = o.capture;
  SteadyClock clock;
  scip::UrgDriver driver(std::move(link), clock, cfg);
  if (!driver.connect()) {
    if (driver.stats().busy > 0) {
      // One owner per port: a probe never talks through a port a daemon is using.
      std::cerr << "eyecontact probe laser: " << driver.last_error()
                << "; not probing a port that another program uses\n";
      return eyecontact::kExitFailure;
    }
    std::cerr << "eyecontact probe laser: no URG-04LX on " << where << ": " << driver.last_error()
              << "\n";
    return eyecontact::kExitFailure;
  }
  const auto pp = driver.params();
  const auto vv = driver.version().value_or(scip::VersionInfo{});
  const auto ii = driver.sensor_state();
  const auto timeout = std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1000.0));

  if (!o.json) {
    std::cout << fmt::format(
        "{}\n  model {}\n  vendor {}, product {}\n  firmware {}, protocol {}, serial {}\n"
        "  range {}..{} mm, ARES {}, steps {}..{} (front {}), {} rpm\n",
        driver.describe(), pp->model, vv.vendor, vv.product, vv.firmware, vv.protocol, vv.serial,
        pp->dmin_mm, pp->dmax_mm, pp->ares, pp->amin, pp->amax, pp->afrt, pp->scan_rpm);
    if (ii) std::cout << "  status: " << ii->status << " (laser " << ii->laser << ")\n";
  }
  nlohmann::json scans = nlohmann::json::array();
  LaserScan scan;
  for (int i = 0; i < o.scans; ++i) {
    if (!driver.read(scan, timeout)) {
      std::cerr << "eyecontact probe laser: " << where << ": no scan within " << o.timeout_s
                << " s (" << (driver.last_error().empty() ? "timeout" : driver.last_error())
                << ")\n";
      return eyecontact::kExitFailure;
    }
    const auto* first = scan.ranges_mm.data();
    if (o.json) {
      scans.push_back({{"timestamp_ms", scan.sensor_ms},
                       {"host_stamp_ns", scan.stamp.count()},
                       {"seq", scan.seq},
                       {"first_step", scan.first_step},
                       {"ranges_mm", std::vector<std::uint16_t>(first, first + scan.count)}});
    } else {
      const auto mid = scan.count / 2;
      std::cout << fmt::format("  scan {}: sensor {} ms, {} steps from {}, front {} mm\n", scan.seq,
                               scan.sensor_ms, scan.count, scan.first_step,
                               scan.count ? scan.ranges_mm[mid] : 0);
    }
  }
  const auto stats = driver.stats();
  const auto offset = driver.calibrated_offset();
  driver.close();

  if (o.json) {
    nlohmann::json j = {{"link", driver.describe()},
                        {"model", pp->model},
                        {"vendor", vv.vendor},
                        {"product", vv.product},
                        {"firmware", vv.firmware},
                        {"protocol", vv.protocol},
                        {"serial", vv.serial},
                        {"dmin_mm", pp->dmin_mm},
                        {"dmax_mm", pp->dmax_mm},
                        {"ares", pp->ares},
                        {"amin", pp->amin},
                        {"amax", pp->amax},
                        {"afrt", pp->afrt},
                        {"scan_rpm", pp->scan_rpm},
                        {"scip11_switched", stats.scip11_switches > 0},
                        {"scans", scans},
                        {"errors", errors_json(stats)}};
    if (ii) j["status"] = ii->status;
    if (offset) j["tm_offset_ns"] = offset->count();
    std::cout << j.dump() << "\n";
  } else {
    std::cout << fmt::format("  errors: {} dropped scans, {} garbage lines, {} sum warnings\n",
                             stats.dropped_bad_sum + stats.dropped_bad_status +
                                 stats.dropped_malformed,
                             stats.garbage_lines, stats.sum_warnings);
  }
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_probe_laser) {
  auto* cmd = eyecontact::apps::group(root, "probe", "talk to a device")
                  ->add_subcommand("laser", "bring up a URG-04LX; print what it says and N scans");
  static ProbeLaserOptions o;
  cmd->add_option("--port", o.port, "serial device (e.g. /dev/ttyACM0 or an emulator's --link)");
  cmd->add_option("--baud", o.baud, "bit rate tried first (RS-232; no effect on USB)")
      ->check(CLI::IsMember({4800u, 9600u, 19200u, 38400u, 57600u, 115200u}));
  cmd->add_option("--tcp", o.tcp, "HOST:PORT of an Ethernet SCIP sensor instead of --port");
  cmd->add_option("--scans", o.scans, "how many scans to print")->check(CLI::Range(0, 100000));
  cmd->add_flag("--json", o.json, "print one JSON object");
  cmd->add_option("--timeout", o.timeout_s, "seconds to wait for each scan")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--capture", o.capture, "write the raw bytes received to FILE (+ FILE.times)");
  cmd->add_flag("--no-tm", o.no_tm, "skip the TM0/TM1/TM2 clock calibration");
  cmd->callback([&ctx] { ctx.exit_code = run_probe_laser(o); });
}
