# sim: the virtual room and participant that feed the device emulators (issue 7). Deterministic
# library classes; the daemon's threads, devices and clocks wire them (runtime).
# behaviour for the SRM's rules and the action names (one concept, one name).
eyecontact_module(sim
  SOURCES room.cpp participant.cpp sensors.cpp fault_plan.cpp
  DEPENDS eyecontact::core eyecontact::devices eyecontact::behaviour)
