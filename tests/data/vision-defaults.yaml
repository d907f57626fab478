# The vision defaults only (tests/integration: eyecontact head), independent of the robot config.
vision:
  detector: blazeface
  landmarks: dlib68
