#pragma once
// Session: the experiment logic that the central loop ticks (read -> update -> write). It owns
// the session clock's view of time (t = seconds since session start) and the latest state of
// every input; the eye-contact state machine plugs in here (issue 6).

#include <optional>
#include <string>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/devices/fault_monitor.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/tick_loop.hpp"

namespace eyecontact {

struct SessionInfo {
  std::string id;
  std::string participant;
  Condition condition = Condition::M4;
  bool sim = false;
  bool fast = false;
  std::uint64_t seed = 0;
  std::optional<Situation> situation;  // sim: the scripted one
  Nanos duration{std::chrono::seconds(120)};
  Nanos observe{std::chrono::seconds(60)};
};

// What the loop knows of the world at the start of a tick.
struct WorldSnapshot {
  std::optional<BodySet> bodies;
  std::optional<HeadObservation> head;
  std::optional<SituationEstimate> situation;
  std::optional<PtuState> ptu;
  std::optional<GazeObservation> gaze;
  // Device faults (devices/fault_monitor.hpp): hold the FSM and the head; a PTU fault this tick.
  bool hold = false;
  bool ptu_fault = false;
};

class BehaviourShell;

class Session {
 public:
  Session(SessionInfo info, Channels& channels, RecordSink& records, Nanos origin);

  // The behaviour shell the loop runs after reading (none: the session only records).
  void attach(BehaviourShell* behaviour) { behaviour_ = behaviour; }
  // The devices whose health the loop watches (null = not configured), at set-up.
  void watch(const std::array<const DeviceHealth*, kWatchedDevices>& health,
             FaultMonitorParams params);
  const FaultMonitor* faults() const { return faults_ ? &*faults_ : nullptr; }
  const BehaviourShell* behaviour() const { return behaviour_; }
  // The watched devices' health as the last read() saw it; watched(i): device i is configured.
  const std::array<HealthSnapshot, kWatchedDevices>& health() const { return snapshots_; }
  bool watched(std::size_t i) const { return health_[i] != nullptr; }
  void read(Nanos now);
  void update(Nanos now);
  void write(Nanos now);
  bool done() const { return done_; }

  const SessionInfo& info() const { return info_; }
  const WorldSnapshot& world() const { return world_; }
  // Seconds since the session started, on the session clock.
  double t(Nanos now) const { return to_seconds(now - origin_); }
  Nanos origin() const { return origin_; }
  bool observing(Nanos now) const { return now - origin_ < info_.observe; }

 private:
  SessionInfo info_;
  Channels& channels_;
  RecordSink& records_;
  Nanos origin_;
  WorldSnapshot world_;
  BehaviourShell* behaviour_ = nullptr;
  bool done_ = false;
  std::array<const DeviceHealth*, kWatchedDevices> health_{};
  std::optional<FaultMonitor> faults_;
  std::array<HealthSnapshot, kWatchedDevices> snapshots_{};
  // Scratch values the latest-value boxes are read into (no allocation in the tick).
  BodySet bodies_;
  HeadObservation head_;
  SituationEstimate situation_;
  PtuState ptu_;
  GazeObservation gaze_;
  bool fresh_ptu_ = false;
};

}  // namespace eyecontact
