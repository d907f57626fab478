#pragma once
// PtuEmulator: a PTU-D46 on a pseudo-terminal — the deterministic PtuModel (model.hpp) wrapped in
// a thread that moves bytes between a PtyDevice and the model on a real-time Clock. A driver opens
// the symlink exactly as it opens /dev/ptu. On top of the model's Faults (garbage lines, dropped
// bytes, silence, busy start-up) it adds link-level faults: the cable pulled and plugged back.
//
// Threading: the emulator's own thread owns the pty and steps the model; every public method may
// be called from any other thread (the model sits behind a mutex, pty actions are handed to the
// thread). Destruction stops the thread and removes the symlink.

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/serial/pty.hpp"

namespace eyecontact::ptu {

struct PtuEmulatorOptions {
  std::string link_path;  // where the symlink to the pty slave goes
  Params params{};
  Faults faults{};
  // Link faults, from the emulator's start: the cable goes at unplug_after and comes back
  // replug_after later (Part C #10: ENOENT while it is gone).
  std::optional<Nanos> unplug_after;
  Nanos replug_after = std::chrono::seconds(1);
  // The unit stops answering at silence_after for silence_for (flir_ptu #14, #20).
  std::optional<Nanos> silence_after;
  Nanos silence_for = std::chrono::seconds(1);
  // Keep every byte the host sent (tests check that no out-of-limit command was ever written).
  bool record_input = false;
};

class PtuEmulator {
 public:
  // Creates the pty and symlink (throws std::system_error/runtime_error if it cannot: refusing
  // to start) and starts the thread. The model powers on now.
  PtuEmulator(PtuEmulatorOptions options, Clock& clock);
  ~PtuEmulator();
  PtuEmulator(const PtuEmulator&) = delete;
  PtuEmulator& operator=(const PtuEmulator&) = delete;

  const std::string& link_path() const { return options_.link_path; }
  std::string slave_path() const;

  // Link faults on demand (applied by the thread within a few milliseconds).
  void unplug();
  void replug();
  bool plugged() const { return plugged_.load(); }
  // Model faults on demand, under the model's lock.
  void set_silent(bool silent);
  void with_faults(const std::function<void(Faults&)>& change);
  // A power cycle with new parameters (another unit, other limits after a reset): the model
  // restarts, with its power-up homing, at the same path. The pty stays (a USB adapter that is
  // not unplugged).
  void power_cycle(Params params);

  // Observers (locked copies).
  ModelStats model_stats() const;
  double position_pos(Axis axis) const;
  // The unit's position and velocity (positions, positions/s) now: the model is run up to the
  // present first, so this is where the head physically is, whatever the host last heard.
  void state_now(Axis axis, double& position_pos, double& velocity_pos_s);
  bool moving(Axis axis) const;
  std::string received() const;  // every byte the host sent, when record_input
  std::uint64_t unplugs() const { return unplugs_.load(); }

 private:
  void run();
  Nanos elapsed() const { return clock_.now() - start_; }

  PtuEmulatorOptions options_;
  Clock& clock_;
  Nanos start_;
  serial::PtyDevice pty_;
  mutable std::mutex mutex_;  // guards model_, received_, slave_path_
  PtuModel model_;
  std::string received_;
  std::string slave_path_;
  std::atomic<bool> stop_{false};
  std::atomic<int> plug_request_{0};  // +1 replug, -1 unplug, 0 none
  std::atomic<bool> plugged_{true};
  std::atomic<std::uint64_t> unplugs_{0};
  std::thread thread_;
};

}  // namespace eyecontact::ptu
