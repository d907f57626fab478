#pragma once
// The URG-04LX and PTU-D46 drivers of a session, whatever their links lead to: the robot's
// serial ports, a simulated lab's pty emulators or in-process device models. Every rig makes its
// links and hands them here, so the three worlds run the same driver code on the same bytes.

#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/devices/fault_monitor.hpp"
#include "eyecontact/runtime/pipeline.hpp"

namespace eyecontact {

namespace serial {
class Link;
}
namespace scip {
class UrgDriver;
}
namespace ptu {
class PtuDriver;
}

class DeviceDrivers {
 public:
  // The link to a configured port, opened now and kept (with its lock: one owner per port). A
  // port another process owns throws std::runtime_error naming the port and the owner's PID; a
  // port that is absent or fails otherwise is the driver's to report and retry. tcp:HOST:PORT
  // is not a file: nothing to lock, connected by the driver.
  static std::unique_ptr<serial::Link> open_port(const std::string& port, int baud,
                                                 const char* device);

  struct Line {
    std::unique_ptr<serial::Link> link;  // null: the device is not configured
    std::string name;                    // for the log (the port, or the model's description)
    Clock* clock = nullptr;              // the clock the driver runs on
  };
  // Captures (laser.scip, ptu.log) in `folder` when devices.capture. The PTU's motion settings
  // and the reach checks of the configured head motions come from `config`.
  DeviceDrivers(const Config& config, const std::filesystem::path& folder, Line laser, Line ptu);
  ~DeviceDrivers();
  DeviceDrivers(const DeviceDrivers&) = delete;
  DeviceDrivers& operator=(const DeviceDrivers&) = delete;

  scip::UrgDriver* laser() const { return laser_.get(); }
  ptu::PtuDriver* ptu() const { return ptu_.get(); }
  bool bring_up_ptu(Nanos budget);
  // Fills Components::laser and ::ptu, and the laser's and PTU's health.
  void fill(Components& k) const;
  void fill(std::array<const DeviceHealth*, kWatchedDevices>& health) const;
  // "laser NAME, PTU NAME" (none where not configured), each with `laser_note` / `ptu_note`.
  std::string describe(const std::string& laser_note = {}, const std::string& ptu_note = {}) const;
  // Closes both drivers (QT to the laser, links closed); idempotent.
  void close();

 private:
  std::string laser_name_, ptu_name_;
  std::unique_ptr<scip::UrgDriver> laser_;
  std::unique_ptr<ptu::PtuDriver> ptu_;
};

}  // namespace eyecontact
