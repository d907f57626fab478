#include "launch.hpp"

#include <iostream>
#include <memory>
#include <variant>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/runtime/rig.hpp"
#include "eyecontact/runtime/robot_rig.hpp"
#if EYECONTACT_SIM
#include "eyecontact/sim/emulated_rig.hpp"
#include "eyecontact/sim/fault_plan.hpp"
#include "eyecontact/sim/lockstep_rig.hpp"
#endif

namespace eyecontact::apps {

bool simulation_built() { return EYECONTACT_SIM != 0; }

int run_daemon(const DaemonOptions& o, [[maybe_unused]] const std::vector<std::string>& sim_faults) {
  if (o.sim && !simulation_built()) {
    std::cerr << "eyecontactd: --sim: this eyecontactd is built for the robot only "
                 "(EYECONTACT_SIM=OFF)\n";
    return kExitUsage;
  }
#if EYECONTACT_SIM
  // The planned faults as one plan (each was checked on the command line; here they must not
  // overlap on one device), before anything is created.
  std::vector<sim::PlannedFault> plan;
  {
    std::vector<sim::PlannedFault> faults;
    for (const std::string& f : sim_faults) faults.push_back(*sim::parse_planned_fault(f, nullptr));
    std::string error;
    auto checked = sim::make_fault_plan(std::move(faults), &error);
    if (!checked) {
      std::cerr << "eyecontactd: --sim-fault: " << error
                << "\nTry 'eyecontactd --help' for usage.\n";
      return kExitUsage;
    }
    plan = std::move(*checked);
  }
#endif
  std::variant<SessionSetup, int> prepared = prepare_session(o);
  if (const int* code = std::get_if<int>(&prepared)) return *code;
  const SessionSetup& setup = std::get<SessionSetup>(prepared);

  // The world: devices run on the steady clock (serial lines and emulators live in real time);
  // the lockstep rig brings its own virtual clock.
  SteadyClock steady;
  std::unique_ptr<Rig> rig;
  try {
#if EYECONTACT_SIM
    if (o.sim && o.fast) {
      rig = std::make_unique<LockstepRig>(setup.config, setup.folder);
    } else if (o.sim) {
      rig = std::make_unique<EmulatedRig>(setup.config, setup.folder, steady, std::move(plan));
    }
#endif
    if (!rig) rig = std::make_unique<RobotRig>(setup.config, setup.folder, steady);
  } catch (const std::exception& e) {
    return refuse_devices(e.what());
  }
  return run_session(setup, *rig, rig->mode());
}

}  // namespace eyecontact::apps
