#pragma once
// The simulated lab's devices, as both simulated rigs build them: the room the URG-04LX sees
// (walls, and the participant's body ellipse once the virtual participant moves it) and the
// PTU-D46-17 the robot head turns on (sim.ptu_step_mode, sim.ptu_accel_deg_s2, sim.homing_s).

#include "eyecontact/core/config.hpp"
#include "eyecontact/devices/ptu/model.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"

namespace eyecontact::sim {

scip::RoomSceneConfig lab_room_scene(const Config& c);
ptu::Params lab_ptu_params(const Config& c);

}  // namespace eyecontact::sim
