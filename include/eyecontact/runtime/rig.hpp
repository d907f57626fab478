#pragma once
// The seam between a session and the world it runs in. A session (runtime/daemon.hpp:
// run_session) needs from its world only this: the sources and sinks the pipeline's threads
// read and write (laser, head input, pan-tilt unit), the devices' health for the fault monitor,
// one line for the operator log, the PTU as it came up, and an orderly stop; and how it must run
// (RunMode). Three rigs provide it:
//   RobotRig     (runtime/robot_rig.hpp)    the robot's serial ports, camera or UDP head input, FDM
//   EmulatedRig  (sim/emulated_rig.hpp)     the same drivers on pty emulators, the virtual
//                                           participant, planned device faults; real time
//   LockstepRig  (sim/lockstep_rig.hpp)     the same drivers on the device models in-process, on
//                                           a virtual clock: one thread, as fast as the CPU goes
// eyecontactd picks one (src/apps/launch.cpp); the runtime never sees the simulation's classes.

#include <array>
#include <string>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/devices/fault_monitor.hpp"
#include "eyecontact/runtime/pipeline.hpp"

namespace eyecontact {

namespace ptu {
class PtuDriver;
}

// How a session runs: its clock and the policies that differ between real time and lockstep.
struct RunMode {
  Clock* session_clock = nullptr;  // steady (robot, emulated lab) or the lockstep rig's virtual
  // One thread steps every stage once a tick (deterministic, as fast as possible); otherwise
  // each stage has its thread and the loop ticks in real time.
  bool lockstep = false;
  bool record_waits_when_full = false;  // the record writer never drops (lockstep: time waits)
  // Records written in batches by the thread that makes them (RecordWriter::Options::
  // batch_bytes), not one write() each by the writer's thread: lockstep, where nothing waits for
  // the disk in real time. A crash loses at most the unflushed batch; real time keeps each
  // record on disk as it is made.
  bool record_batches = false;
  bool wall_time_in_record = true;      // false: byte-identical reruns of a seed
  bool realtime_requests = true;        // ask for SCHED_FIFO and locked memory (config permitting)
  bool eyes = true;                     // the eye display renders on its thread
  // Speech in real time: played (config permitting) or paced as if played. Otherwise each
  // utterance is synthesised while the session clock stands still.
  bool speech_in_real_time = true;
  bool simulated = false;  // a virtual participant: session_start says sim, truth records exist
};

class Rig {
 public:
  virtual ~Rig() = default;

  virtual RunMode mode() = 0;
  // The laser, the head input and the PTU (null where none); the session adds the body tracker
  // and the SRM it owns.
  virtual Components components() = 0;
  // Each watched device's health (null = not configured).
  virtual std::array<const DeviceHealth*, kWatchedDevices> health() const = 0;
  // One line for the operator log: what is wired to what.
  virtual std::string describe() const = 0;
  // The vision models loaded (keys under vision.models); none in a simulated lab.
  virtual std::vector<std::string> vision_models() const { return {}; }
  // Before the session starts (no stage thread yet): the PTU up within `budget`; false without
  // a PTU or when it is not up by then (its driver keeps trying once the ptu-driver stage runs).
  virtual bool bring_up_ptu(Nanos budget) = 0;
  // The PTU as its driver found it at bring-up; null without a PTU. Only while no stage runs.
  virtual const ptu::PtuDriver* ptu_driver() const = 0;
  // Before the stage threads start: the session's channels (the rig's world may read what the
  // robot does and publish the FDM's verdict) and record (session time zero at `origin`).
  virtual void attach(Channels& channels, RecordSink* records, Nanos origin) = 0;
  // Planned device faults end (a simulated device comes back); before the session's last
  // steps. Idempotent.
  virtual void end_faults() {}
  // The world's threads stop and the drivers close their links (QT to the laser); after the
  // stage threads have stopped. Idempotent.
  virtual void stop() = 0;
};

}  // namespace eyecontact
