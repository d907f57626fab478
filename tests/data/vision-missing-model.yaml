# A config whose BlazeFace model does not exist (tests/integration: eyecontact head).
vision:
  models:
    blazeface: models/not-fetched/blazeface.onnx
