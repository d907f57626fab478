# tracking (BTM): distance image, ellipse particle filter, track manager. Interface only so far.
eyecontact_module(tracking DEPENDS eyecontact::core)
