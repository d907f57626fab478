#include "eyecontact/sim/fault_injector.hpp"

#include <algorithm>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/devices/ptu/emulator.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/runtime/realtime.hpp"

namespace eyecontact {

using namespace std::chrono_literals;
using sim::PlannedFault;

namespace {
// What "garbage" means on each line (the emulators' own fault models, docs/protocols.md A10/B):
// noise lines before half the replies, and corrupt sums on some scan data lines.
scip::UrgFaults laser_garbage() {
  scip::UrgFaults f;
  f.garbage_probability = 0.5;
  f.bad_data_sum_probability = 0.02;
  return f;
}
constexpr double kPtuGarbageLineProbability = 0.5;
constexpr auto kStep = 20ms;  // the thread's longest sleep: stop() is prompt
}  // namespace

FaultInjector::FaultInjector(std::vector<PlannedFault> plan, scip::UrgEmulator* laser,
                             ptu::PtuEmulator* ptu, Clock& clock, Nanos origin,
                             RecordSink* records)
    : plan_(std::move(plan)), laser_(laser), ptu_(ptu), clock_(clock), origin_(origin),
      records_(records), active_(plan_.size(), false) {
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    events_.push_back({origin_ + from_seconds(plan_[i].at_s), i, true});
    events_.push_back({origin_ + from_seconds(plan_[i].at_s + plan_[i].for_s), i, false});
  }
  std::stable_sort(events_.begin(), events_.end(),
                   [](const Event& a, const Event& b) { return a.at < b.at; });
}

FaultInjector::~FaultInjector() { stop(); }

void FaultInjector::start() {
  if (thread_.joinable() || events_.empty()) return;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void FaultInjector::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  // A fault still running ends with the session: the emulators are left healthy.
  for (std::size_t i = 0; i < plan_.size(); ++i)
    if (active_[i]) apply(plan_[i], false);
}

void FaultInjector::apply(const PlannedFault& f, bool begin) {
  const bool laser = f.device == PlannedFault::Device::kLaser;
  if (laser && laser_ == nullptr) return;
  if (!laser && ptu_ == nullptr) return;
  switch (f.kind) {
    case PlannedFault::Kind::kUnplug:
      if (laser) {
        begin ? laser_->unplug() : laser_->replug();
      } else {
        begin ? ptu_->unplug() : ptu_->replug();
      }
      break;
    case PlannedFault::Kind::kSilence:
      laser ? laser_->set_silent(begin) : ptu_->set_silent(begin);
      break;
    case PlannedFault::Kind::kGarbage:
      if (laser) {
        laser_->set_faults(begin ? laser_garbage() : scip::UrgFaults{});
      } else {
        ptu_->with_faults([&](ptu::Faults& pf) {
          pf.garbage_line_probability = begin ? kPtuGarbageLineProbability : 0.0;
        });
      }
      break;
  }
  const std::size_t i = static_cast<std::size_t>(&f - plan_.data());
  active_[i] = begin;
  ++applied_;
  logging::get("sim")->info("injected fault: {} {} {}", to_string(f.device), to_string(f.kind),
                            begin ? "starts" : "ends");
  if (records_ != nullptr) {
    Record r(to_seconds(clock_.now() - origin_), "sim_fault");
    r.field("device", to_string(f.device))
        .field("kind", to_string(f.kind))
        .field("phase", begin ? "start" : "end");
    records_->submit(r);
  }
}

void FaultInjector::run() {
  set_thread_name("fault-injector");
  for (const Event& e : events_) {
    while (!stop_.load()) {
      const Nanos now = clock_.now();
      if (now >= e.at) break;
      clock_.sleep_until(std::min(e.at, now + Nanos(kStep)));
    }
    if (stop_.load()) return;
    apply(plan_[e.fault], e.begin);
  }
}

}  // namespace eyecontact
