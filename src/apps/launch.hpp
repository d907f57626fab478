#pragma once
// eyecontactd's choice of world: prepare the session, make its rig — the robot, or (built with
// EYECONTACT_SIM, the default) the emulated lab in real time or in lockstep — and run it.
// Used by eyecontactd and by `eyecontact study`, which runs each participant's session in a
// child process.

#include <string>
#include <vector>

#include "eyecontact/runtime/daemon.hpp"

namespace eyecontact::apps {

// Whether this build has the simulated lab (`--sim`); false with -DEYECONTACT_SIM=OFF.
bool simulation_built();

// One session; returns the process exit code. `sim_faults`: `--sim-fault` specifications
// (already checked), real-time --sim only.
int run_daemon(const DaemonOptions& options, const std::vector<std::string>& sim_faults = {});

}  // namespace eyecontact::apps
