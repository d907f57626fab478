# vision (HDTM, FDM): camera capture, face detection, head pose, UDP head input. Interface only so far.
eyecontact_module(vision DEPENDS eyecontact::core)
