# sim: the virtual room and participant that feed the device emulators. Nothing here yet (issue 7).
eyecontact_module(sim DEPENDS eyecontact::core eyecontact::devices eyecontact::behaviour)
