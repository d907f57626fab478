# behaviour (SRM, ECM): situation rules, the eye-contact state machine, method ladders.
# Interface only so far.
eyecontact_module(behaviour DEPENDS eyecontact::core eyecontact::tracking eyecontact::vision eyecontact::output)
