# output (EBM, speech): eye renderer and espeak-ng speech. Nothing here yet (issue 6).
eyecontact_module(output DEPENDS eyecontact::core)
