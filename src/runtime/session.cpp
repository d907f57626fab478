#include "eyecontact/runtime/session.hpp"

#include "eyecontact/core/record.hpp"
#include "eyecontact/runtime/behaviour_shell.hpp"
#include "eyecontact/runtime/signals.hpp"

namespace eyecontact {

Session::Session(SessionInfo info, Channels& channels, RecordSink& records, Nanos origin)
    : info_(std::move(info)), channels_(channels), records_(records), origin_(origin) {}

void Session::watch(const std::array<const DeviceHealth*, kWatchedDevices>& health,
                    FaultMonitorParams params) {
  health_ = health;
  faults_.emplace(params, records_);
  for (std::size_t i = 0; i < kWatchedDevices; ++i)
    if (health_[i] != nullptr) faults_->watch(static_cast<WatchedDevice>(i));
}

void Session::read(Nanos now) {
  if (channels_.bodies.take(bodies_)) world_.bodies = bodies_;
  if (channels_.heads.take(head_)) world_.head = head_;
  if (channels_.situation.take(situation_)) world_.situation = situation_;
  if (channels_.gaze.take(gaze_)) world_.gaze = gaze_;
  fresh_ptu_ = channels_.ptu_state.take(ptu_);
  if (fresh_ptu_) world_.ptu = ptu_;
  if (faults_) {
    for (std::size_t i = 0; i < kWatchedDevices; ++i)
      if (health_[i] != nullptr) snapshots_[i] = health_[i]->snapshot();
    faults_->tick(now - origin_, snapshots_);
    world_.hold = faults_->held();
    world_.ptu_fault = faults_->ptu_fault_now();
  }
}

void Session::update(Nanos now) {
  // 1 ms of tolerance: 1/30 s is not a whole number of nanoseconds, so 600 periods of 33.333333 ms
  // end 200 ns before 20 s; without it a fast session would run one tick too many.
  if (now - origin_ + std::chrono::milliseconds(1) >= info_.duration) done_ = true;
  // The operator's override (a signal or the console), recorded with its source before the FSM
  // acts on it: the same record whichever way it came.
  const OperatorRequest op = take_operator_request();
  if (op.op != OperatorOverride::kNone) {
    Record r(t(now), "operator");
    r.field("action", op.op == OperatorOverride::kAbort ? "abort" : "next")
        .field("source", to_string(op.source));
    if (behaviour_ != nullptr) r.field("state", behaviour_->fsm().state());
    records_.submit(r);
  }
  if (behaviour_ != nullptr) behaviour_->tick(now, world_, op.op);
}

void Session::write(Nanos now) {
  // Measured PTU position, as often as the driver reports it (the `ptu` record needs >= 10 Hz while moving).
  if (fresh_ptu_ && ptu_.connected) {
    Record r(t(now), "ptu");
    r.field("pan_deg", rad_to_deg(ptu_.pan_rad), 3)
        .field("tilt_deg", rad_to_deg(ptu_.tilt_rad), 3)
        .field("moving", ptu_.moving);
    records_.submit(r);
  }
}

}  // namespace eyecontact
