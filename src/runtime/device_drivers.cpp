#include "eyecontact/runtime/device_drivers.hpp"

#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/devices/scip/urg_driver.hpp"
#include "eyecontact/devices/serial/link.hpp"

namespace eyecontact {

namespace {

// The head motions of the method (behaviour.*, paper §4.3) whose reach the PTU driver checks.
std::vector<ptu::MotionCheck> motion_checks(const Config& c) {
  return {{"HT", c.behaviour.ht_speed_rad_s, 0.0},
          {"HS", c.behaviour.hs_speed_rad_s, 2.0 * c.behaviour.hs_amplitude_rad},
          {"AWAY", c.behaviour.away_speed_rad_s, 0.0}};
}

}  // namespace

std::unique_ptr<serial::Link> DeviceDrivers::open_port(const std::string& port, int baud,
                                                       const char* device) {
  if (port.rfind("tcp:", 0) == 0) {
    const auto colon = port.rfind(':');
    return serial::make_tcp_link(port.substr(4, colon - 4),
                                 static_cast<unsigned short>(std::stoi(port.substr(colon + 1))));
  }
  auto link = serial::make_serial_link(port, static_cast<unsigned>(baud));
  if (!link->open() && link->busy())
    throw std::runtime_error(fmt::format("{} port {}", device, link->error()));
  return link;
}

DeviceDrivers::DeviceDrivers(const Config& c, const std::filesystem::path& folder, Line laser,
                             Line ptu)
    : laser_name_(std::move(laser.name)), ptu_name_(std::move(ptu.name)) {
  if (laser.link) {
    scip::UrgDriverConfig dc;
    if (c.devices.capture) dc.capture_path = (folder / "laser.scip").string();
    laser_ = std::make_unique<scip::UrgDriver>(std::move(laser.link), *laser.clock, dc);
  }
  if (ptu.link) {
    ptu::PtuDriverOptions po;
    if (c.devices.capture) po.capture_path = (folder / "ptu.log").string();
    po.accel_rad_s2 = c.devices.ptu.accel_rad_s2;
    po.base_speed_rad_s = c.devices.ptu.base_speed_rad_s;
    po.motion_checks = motion_checks(c);
    ptu_ = std::make_unique<ptu::PtuDriver>(std::move(ptu.link), *ptu.clock, po);
  }
}

DeviceDrivers::~DeviceDrivers() { close(); }

bool DeviceDrivers::bring_up_ptu(Nanos budget) { return ptu_ && ptu_->bring_up(budget); }

void DeviceDrivers::fill(Components& k) const {
  k.laser = laser_.get();
  k.ptu = ptu_.get();
}

void DeviceDrivers::fill(std::array<const DeviceHealth*, kWatchedDevices>& h) const {
  if (laser_) h[static_cast<std::size_t>(WatchedDevice::kLaser)] = &laser_->health();
  if (ptu_) h[static_cast<std::size_t>(WatchedDevice::kPtu)] = &ptu_->health();
}

std::string DeviceDrivers::describe(const std::string& laser_note,
                                    const std::string& ptu_note) const {
  return fmt::format("laser {}{}, PTU {}{}", laser_ ? laser_name_ : "none",
                     laser_ ? laser_note : "", ptu_ ? ptu_name_ : "none", ptu_ ? ptu_note : "");
}

void DeviceDrivers::close() {
  laser_.reset();
  ptu_.reset();
}

}  // namespace eyecontact
