#include "eyecontact/devices/fault_monitor.hpp"

namespace eyecontact {

std::string_view to_string(DeviceFault f) {
  switch (f) {
    case DeviceFault::kNone: return "none";
    case DeviceFault::kUnplugged: return "unplugged";
    case DeviceFault::kIoError: return "io_error";
    case DeviceFault::kOpenFailed: return "open_failed";
    case DeviceFault::kSilent: return "silent";
    case DeviceFault::kGarbage: return "garbage";
    case DeviceFault::kHardware: return "hardware_error";
    case DeviceFault::kLostSettings: return "lost_settings";
    case DeviceFault::kBusy: return "busy";
  }
  return "unknown";
}

std::string_view to_string(WatchedDevice d) {
  switch (d) {
    case WatchedDevice::kLaser: return "laser";
    case WatchedDevice::kPtu: return "ptu";
    case WatchedDevice::kCamera: return "camera";
    case WatchedDevice::kFdm: return "fdm";
  }
  return "unknown";
}

FaultMonitor::FaultMonitor(FaultMonitorParams params, RecordSink& records)
    : params_(params), records_(records) {}

void FaultMonitor::watch(WatchedDevice d) { dev_[index(d)].watched = true; }

void FaultMonitor::fault_record(Nanos t, WatchedDevice d, DeviceFault what, bool recovered,
                                const Nanos* down_for, std::uint64_t count) {
  Record r(to_seconds(t), "fault");
  r.field("device", to_string(d)).field("what", to_string(what)).field("recovered", recovered);
  if (down_for != nullptr) r.field("down_s", to_seconds(*down_for), 3);
  if (count != 0) r.field("count", count);
  records_.submit(r);
  if (!recovered || what == DeviceFault::kGarbage) ++faults_;
}

void FaultMonitor::tick(Nanos t, const std::array<HealthSnapshot, kWatchedDevices>& snapshots) {
  ptu_fault_now_ = false;
  const Nanos settle = from_seconds(params_.settle_s);
  bool hold = false;
  for (std::size_t i = 0; i < kWatchedDevices; ++i) {
    Device& d = dev_[i];
    if (!d.watched) continue;
    const auto which = static_cast<WatchedDevice>(i);
    const HealthSnapshot& s = snapshots[i];
    bool fault_now = false;
    // Failures since the last tick (one record for a burst: the device is down once).
    if (s.downs > d.prev.downs) {
      fault_now = true;
      if (d.state != State::kDown) {
        d.state = State::kDown;
        d.what = s.last;
        d.down_since = t;
        d.busy = false;
        d.faulted = true;
        fault_record(t, which, d.what, false, nullptr, 0);
      }
    }
    // Down for another reason (unplugged, silent …), and a reopen found the port owned by
    // another process: a fault of its own, with its own recovery record below.
    if (s.busy > d.prev.busy && d.state == State::kDown && d.what != DeviceFault::kBusy &&
        !d.busy) {
      fault_now = true;
      d.busy = true;
      d.busy_since = t;
      fault_record(t, which, DeviceFault::kBusy, false, nullptr, 0);
    }
    // Back: a scan, a reply, a frame since the failure.
    if (s.up) {
      if (d.state == State::kDown) {
        const Nanos down_for = t - d.down_since;
        fault_record(t, which, d.what, true, &down_for, 0);
        if (d.busy) {
          const Nanos busy_for = t - d.busy_since;
          fault_record(t, which, DeviceFault::kBusy, true, &busy_for, 0);
          d.busy = false;
        }
        d.settle_until = t + settle;
      }
      d.state = State::kUp;
    }
    // Garbage: counted every tick, reported at most every garbage_report_s.
    if (s.garbage > d.prev.garbage) {
      fault_now = true;
      d.faulted = true;
      d.garbage_pending += s.garbage - d.prev.garbage;
      d.settle_until = t + settle;
    }
    if (d.garbage_pending != 0 && t >= d.garbage_next) {
      fault_record(t, which, DeviceFault::kGarbage, true, nullptr, d.garbage_pending);
      d.garbage_pending = 0;
      d.garbage_next = t + from_seconds(params_.garbage_report_s);
    }
    if (fault_now && which == WatchedDevice::kPtu) ptu_fault_now_ = true;
    if (d.state != State::kUp || t < d.settle_until) hold = true;
    d.prev = s;
  }
  if (hold && !held_) hold_since_ = t;
  if (hold && !hold_recorded_) {
    // Only a hold that follows a fault is a record; coming up at the start is not trouble.
    bool any_fault = false;
    for (const Device& d : dev_) any_fault = any_fault || (d.watched && d.faulted);
    if (any_fault) {
      Record r(to_seconds(t), "hold");
      r.field("phase", "start");
      r.begin_array("devices");
      for (std::size_t i = 0; i < kWatchedDevices; ++i) {
        const Device& d = dev_[i];
        if (d.watched && (d.state != State::kUp || t < d.settle_until))
          r.element(to_string(static_cast<WatchedDevice>(i)));
      }
      r.end_array();
      records_.submit(r);
      hold_recorded_ = true;
      hold_since_ = t;
      ++holds_;
    }
  }
  if (!hold && hold_recorded_) {
    Record r(to_seconds(t), "hold");
    r.field("phase", "end").field("held_s", to_seconds(t - hold_since_), 3);
    records_.submit(r);
    hold_recorded_ = false;
  }
  held_ = hold;
}

}  // namespace eyecontact
