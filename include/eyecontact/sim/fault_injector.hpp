#pragma once
// FaultInjector: carries out a simulated session's fault plan (`--sim-fault`, sim/fault_plan.hpp)
// on the pty emulators, on its own thread, at the planned session times — the device node
// vanishes and comes back, the device goes silent, the line carries garbage. It writes what it
// did as `sim_fault` records {device, kind, phase: start|end} (simulation truth, like `truth`),
// so that a review or a test can measure how long the daemon took to notice and to recover.
// Real-time simulation only: the daemon refuses a plan with --fast.

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/sim/fault_plan.hpp"

namespace eyecontact {

namespace scip {
class UrgEmulator;
}
namespace ptu {
class PtuEmulator;
}

class FaultInjector {
 public:
  // `origin`: session time zero on `clock`. `records` may be null.
  FaultInjector(std::vector<sim::PlannedFault> plan, scip::UrgEmulator* laser,
                ptu::PtuEmulator* ptu, Clock& clock, Nanos origin, RecordSink* records);
  ~FaultInjector();
  FaultInjector(const FaultInjector&) = delete;
  FaultInjector& operator=(const FaultInjector&) = delete;

  void start();
  void stop();  // ends a running fault (the device comes back) and joins; idempotent
  std::size_t applied() const { return applied_.load(); }

 private:
  struct Event {
    Nanos at{0};
    std::size_t fault = 0;
    bool begin = true;
  };
  void run();
  void apply(const sim::PlannedFault& f, bool begin);

  std::vector<sim::PlannedFault> plan_;
  std::vector<Event> events_;
  scip::UrgEmulator* laser_;
  ptu::PtuEmulator* ptu_;
  Clock& clock_;
  Nanos origin_;
  RecordSink* records_;
  std::vector<bool> active_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> applied_{0};
  std::thread thread_;
};

}  // namespace eyecontact
