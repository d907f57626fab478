eyecontact_test(test_core
  SOURCES test_geometry.cpp test_clock.cpp test_sha256.cpp test_record.cpp test_config.cpp
          test_service_network.cpp test_random.cpp
  DEPENDS eyecontact::core nlohmann_json::nlohmann_json)
eyecontact_test(test_core_threaded
  SOURCES test_spsc_queue.cpp test_mpsc_queue.cpp test_latest_box.cpp test_record_writer.cpp
          test_logging.cpp
  DEPENDS eyecontact::core nlohmann_json::nlohmann_json
  LABELS threaded)
