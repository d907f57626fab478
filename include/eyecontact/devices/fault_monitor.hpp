#pragma once
// FaultMonitor: the loop's view of device trouble. Each tick it takes one HealthSnapshot per
// watched device (devices/device_health.hpp) and
//   - writes a `fault` record {device, what, recovered:false} when a device stops working, and
//     {device, what, recovered:true, down_s} when it works again (both in one tick when a
//     failure and its recovery fall between two ticks); garbage is one record
//     {device, what:"garbage", recovered:true, count} per device and garbage_report_s at most,
//     since the driver resynchronised and carried on; a device that is down already and then
//     finds its port owned by another process gets a `busy` record of its own (and its own
//     recovery record when it works again), since someone else has taken the device;
//   - decides the FSM's hold: held while a watched device is down, has not come up yet, or had a
//     fault less than settle_s ago; writes `hold` {phase:"start", devices[]} and
//     {phase:"end", held_s} around each hold that follows a fault (a device that is merely still
//     coming up at the start of a session holds without records: nothing has gone wrong);
//   - says when a PTU fault appeared this tick (the loop halts the PTU).
// Deterministic: plain inputs (snapshots, session time), records out; no clock, no heap in tick().

#include <array>
#include <cstdint>
#include <string_view>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/devices/device_health.hpp"

namespace eyecontact {

enum class WatchedDevice : std::uint8_t { kLaser, kPtu, kCamera, kFdm };
inline constexpr std::size_t kWatchedDevices = 4;
// The names the records and logs use (the config sections: devices.laser, devices.ptu,
// vision.camera, vision.fdm).
std::string_view to_string(WatchedDevice d);

struct FaultMonitorParams {
  double settle_s = 0.5;          // hold this long after a fault has cleared
  double garbage_report_s = 1.0;  // at most one garbage record per device this often
};

class FaultMonitor {
 public:
  FaultMonitor(FaultMonitorParams params, RecordSink& records);

  // Set-up: this device is configured and reports through snapshots.
  void watch(WatchedDevice d);
  bool watching(WatchedDevice d) const { return dev_[index(d)].watched; }

  // One tick at session time `t`; `snapshots` indexed by WatchedDevice (unwatched ones ignored).
  void tick(Nanos t, const std::array<HealthSnapshot, kWatchedDevices>& snapshots);

  bool held() const { return held_; }
  // A PTU fault (down or garbage) was seen in the last tick.
  bool ptu_fault_now() const { return ptu_fault_now_; }
  bool up(WatchedDevice d) const { return dev_[index(d)].state == State::kUp; }
  // Faults so far: a device stopping, and each garbage report (a recovery is not another fault).
  std::uint64_t faults() const { return faults_; }
  std::uint64_t holds() const { return holds_; }

 private:
  enum class State : std::uint8_t { kComingUp, kUp, kDown };
  struct Device {
    bool watched = false;
    State state = State::kComingUp;
    HealthSnapshot prev;
    DeviceFault what = DeviceFault::kNone;
    Nanos down_since{0};
    bool busy = false;  // a `busy` fault opened while down for another reason
    Nanos busy_since{0};
    Nanos settle_until{0};
    bool faulted = false;          // had a fault since the session started
    std::uint64_t garbage_pending = 0;
    Nanos garbage_next{0};
  };
  static std::size_t index(WatchedDevice d) { return static_cast<std::size_t>(d); }
  void fault_record(Nanos t, WatchedDevice d, DeviceFault what, bool recovered,
                    const Nanos* down_for, std::uint64_t count);

  FaultMonitorParams params_;
  RecordSink& records_;
  std::array<Device, kWatchedDevices> dev_{};
  bool held_ = true;
  bool hold_recorded_ = false;  // a `hold` start record is open
  Nanos hold_since_{0};
  bool ptu_fault_now_ = false;
  std::uint64_t faults_ = 0;
  std::uint64_t holds_ = 0;
};

}  // namespace eyecontact
