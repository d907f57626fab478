# The console's deterministic parts: request decisions, token, snapshot JSON, replay timeline.
eyecontact_test(test_console
  SOURCES test_console_api.cpp test_console_snapshot.cpp test_console_replay.cpp
  DEPENDS eyecontact::console eyecontact::devices nlohmann_json::nlohmann_json)
# The server shell over real sockets (a Beast client in the test): its thread, bounded queues,
# bad requests and clients that never read.
eyecontact_test(test_console_server
  SOURCES test_console_server.cpp
  DEPENDS eyecontact::console nlohmann_json::nlohmann_json
  LABELS threaded
  TIMEOUT 120)
