# Integration tests run the real executables (and, for devices, real pseudo-terminals).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
eyecontact_test(test_daemon
  SOURCES test_daemon.cpp
  DEPENDS nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  LABELS threaded integration
  TIMEOUT 300
  COST 20
  REALTIME_CASES "DaemonBehaviour.*:Daemon.Sigterm*:Daemon.SigintToo:Daemon.SimulationTalksToEmulatedDevices*")
target_compile_definitions(test_daemon PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>")
# Sanitized daemons run several times slower: time limits meant for the release binary scale.
if(EYECONTACT_SANITIZE)
  target_compile_definitions(test_daemon PRIVATE EYECONTACT_SLOW_BUILD=1)
endif()
add_dependencies(test_daemon eyecontactd)

# Operations (issue 9): device flags, crash safety (SIGKILL / SIGTERM mid-session).
eyecontact_test(test_ops
  SOURCES test_ops.cpp
  DEPENDS eyecontact::runtime nlohmann_json::nlohmann_json yaml-cpp
  LABELS threaded integration
  TIMEOUT 300
  COST 20
  REALTIME_CASES "CrashSafety.Sigterm*")
target_compile_definitions(test_ops PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>")
if(EYECONTACT_SANITIZE)
  target_compile_definitions(test_ops PRIVATE EYECONTACT_SLOW_BUILD=1)
endif()
add_dependencies(test_ops eyecontactd)

# Fault handling end to end (issue 9): planned faults on the emulators of a real-time session.
eyecontact_test(test_faults
  SOURCES test_faults.cpp
  DEPENDS nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  LABELS threaded integration
  TIMEOUT 400
  COST 40
  REALTIME_CASES "Faults.PulledLaserCable*:Faults.PtuUnplug*:Faults.AVanishedCamera*")
target_compile_definitions(test_faults PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>")
if(EYECONTACT_SANITIZE)
  target_compile_definitions(test_faults PRIVATE EYECONTACT_SLOW_BUILD=1)
endif()
add_dependencies(test_faults eyecontactd)

# One owner per serial port (issue 16): daemons, probes and emulators as processes on real ptys.
# The Ports cases hold running daemons to "no fault at all" (devices answering within their
# timeouts), so they take the realtime lock.
eyecontact_test(test_ports
  SOURCES test_ports.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS threaded integration
  TIMEOUT 300
  COST 20
  REALTIME_CASES "Ports.*")
target_compile_definitions(test_ports PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>"
                                      EYECONTACT_PATH="$<TARGET_FILE:eyecontact>")
add_dependencies(test_ports eyecontactd eyecontact)

# Soak (issue 9): 2 minutes of real-time simulation with faults, watched from outside; bounds on
# memory growth, overruns, the longest period and lost records (tools/soak). Not under the
# sanitizers: their memory and speed are not the daemon's.
if(NOT EYECONTACT_SANITIZE)
  add_test(NAME soak_short
    COMMAND ${PROJECT_SOURCE_DIR}/tools/soak --bin $<TARGET_FILE_DIR:eyecontactd> --minutes 2
            --faults --sample-s 2)
  set_tests_properties(soak_short PROPERTIES LABELS "soak;integration" TIMEOUT 400 COST 1000
                       RESOURCE_LOCK realtime)
endif()

# The systemd unit, checked by systemd's own tools (skipped where systemd-analyze is missing).
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  add_test(NAME systemd_unit_verifies
           COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-unit $<TARGET_FILE:eyecontactd> 2.5)
  # …and the checker itself can fail: a typo and a unit without hardening are rejected.
  add_test(NAME systemd_unit_check_rejects_typo
           COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-unit $<TARGET_FILE:eyecontactd> 2.5
                   ${PROJECT_SOURCE_DIR}/tests/data/typo.service)
  add_test(NAME systemd_unit_check_rejects_unhardened
           COMMAND ${PROJECT_SOURCE_DIR}/tools/verify-unit $<TARGET_FILE:eyecontactd> 2.5
                   ${PROJECT_SOURCE_DIR}/tests/data/unhardened.service)
  set_tests_properties(systemd_unit_check_rejects_typo PROPERTIES
                       PASS_REGULAR_EXPRESSION "Unknown key 'Restrat'.*printed warnings")
  set_tests_properties(systemd_unit_check_rejects_unhardened PROPERTIES
                       PASS_REGULAR_EXPRESSION "exposure [0-9.]+ is above 2.5")
  # The drop-ins of `eyecontact service-network` name exactly their config's endpoints and verify
  # with the unit.
  add_test(NAME systemd_unit_network_dropin
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-network-dropin $<TARGET_FILE:eyecontact>
                   $<TARGET_FILE:eyecontactd> ${PROJECT_SOURCE_DIR})
  set_tests_properties(systemd_unit_verifies systemd_unit_check_rejects_typo
                       systemd_unit_check_rejects_unhardened systemd_unit_network_dropin
                       PROPERTIES LABELS unit)
endif()

# `eyecontact track` over raw URG-04LX captures made by the sensor model.
eyecontact_test(test_track SOURCES test_track.cpp DEPENDS eyecontact::devices eyecontact::tracking nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_track PRIVATE EYECONTACT_PATH="$<TARGET_FILE:eyecontact>"
                                              EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>")
add_dependencies(test_track eyecontact eyecontactd)

# `eyecontact head` on packaged photos (issue 5): JSON faces, no face, a missing model.
add_test(NAME eyecontact_head_json
         COMMAND $<TARGET_FILE:eyecontact> head --json
                 --config ${PROJECT_SOURCE_DIR}/tests/data/vision-defaults.yaml
                 /usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg
                 /usr/lib/python3/dist-packages/skimage/data/coffee.png
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eyecontact_head_json PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "grace_hopper.jpg\",\"width\":512,\"height\":600,\"faces\":\\[{\"box\":[^\n]*\"quality\":\"fine\",\"yaw_deg\":[^\n]*\"frontal\":true[^\n]*\n[^\n]*coffee.png\",\"width\":600,\"height\":400,\"faces\":\\[\\]}")
add_test(NAME eyecontact_head_missing_model
         COMMAND $<TARGET_FILE:eyecontact> head --config ${PROJECT_SOURCE_DIR}/tests/data/vision-missing-model.yaml
                 /usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eyecontact_head_missing_model PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "vision.models.blazeface: model file 'models/not-fetched/blazeface.onnx' not found.*tools/fetch-models")

# An installed tree (bin/, etc/eyecontact, share/eyecontact/models) finds the model that its
# config names by a relative path, from another working directory (issue 5).
add_test(NAME eyecontact_installed_models
         COMMAND ${CMAKE_COMMAND} -DEYECONTACT=$<TARGET_FILE:eyecontact>
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/installed-models
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_models.cmake)
set_tests_properties(eyecontact_installed_models PROPERTIES LABELS integration)

# The simulated lab (issue 7) and the study runner (issue 8) through the real binaries.
eyecontact_test(test_sim_session
  SOURCES test_sim_session.cpp
  DEPENDS eyecontact::behaviour nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 900
  COST 30
  REALTIME_CASES "RealTimeSim.*")
target_compile_definitions(test_sim_session PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>"
                                            EYECONTACT_PATH="$<TARGET_FILE:eyecontact>")
add_dependencies(test_sim_session eyecontactd eyecontact)

# The operator console (issue 19): a real-time session with --console, headless chromium on its
# page, the overrides, eyecontact replay after a seek and over a truncated record. One case,
# holding the realtime lock (the browser and the session share the machine).
eyecontact_test(test_console_browser
  SOURCES test_console_browser.cpp
  DEPENDS nlohmann_json::nlohmann_json Boost::headers
  LABELS threaded integration
  TIMEOUT 300
  COST 30
  REALTIME_CASES "*")
target_compile_definitions(test_console_browser PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>"
                                        EYECONTACT_PATH="$<TARGET_FILE:eyecontact>")
if(EYECONTACT_SANITIZE)
  target_compile_definitions(test_console_browser PRIVATE EYECONTACT_SLOW_BUILD=1)
endif()
add_dependencies(test_console_browser eyecontactd eyecontact)

# `eyecontact head --benchmark rendered` (issue 20): the coarse grid on one portrait, one JSON
# object whose bins carry every documented field.
add_test(NAME eyecontact_head_benchmark_rendered
         COMMAND $<TARGET_FILE:eyecontact> head --benchmark rendered --quick --textures 1 --jobs 1
                 --json --config ${PROJECT_SOURCE_DIR}/tests/data/vision-defaults.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eyecontact_head_benchmark_rendered PROPERTIES LABELS integration TIMEOUT 600
  PASS_REGULAR_EXPRESSION "{\"benchmark\":\"rendered\",\"detector\":\"blazeface\",\"pose\":\"pnp\",\"frames\":78,\"textures\":\\[\"grace_hopper\"\\],\"bins\":\\[{\"yaw_deg\":-90\\.0,\"n\":6,\"detected\":[0-9.]+,\"fine\":[0-9.]+,\"mae_yaw_deg\":[0-9.]+,\"mae_pitch_deg\":[0-9.]+,\"mae_roll_deg\":[0-9.]+,\"bias_yaw_deg\":[-0-9.]+,\"bias_pitch_deg\":[-0-9.]+,\"bias_roll_deg\":[-0-9.]+,\"correct_side\":[0-9.]+}.*{\"yaw_deg\":90\\.0,\"n\":6,[^]]*\\],\"summary\":{\"detected_within_45\":(0\\.9[0-9]*|1\\.0),")
# `eyecontact head --train-pose` (issue 20): a tiny training run writes a model file that the
# benchmark loads (--pose-model: the learned pose) and runs with.
add_test(NAME eyecontact_head_train_pose
         COMMAND sh -c "\"$1\" head --train-pose \"$2/tiny-pose-model.txt\" --train-frames 24 --train-epochs 3 --jobs 1 --config \"$3\" && head -n 2 \"$2/tiny-pose-model.txt\" && \"$1\" head --benchmark rendered --quick --textures 1 --distance 1 --jobs 1 --json --config \"$3\" --pose-model \"$2/tiny-pose-model.txt\""
                 sh $<TARGET_FILE:eyecontact> ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tests/data/vision-defaults.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eyecontact_head_train_pose PROPERTIES LABELS integration TIMEOUT 600
  PASS_REGULAR_EXPRESSION "eyecontact-pose-mlp 1\nprovenance eyecontact head --train-pose: [0-9]+ samples .*from 24 rendered frames, seed 11, 3 epochs, hidden 64x64, inputs the two PnP poses.*{\"benchmark\":\"rendered\",\"detector\":\"blazeface\",\"pose\":\"learned\",\"frames\":39,")
# The ROS 2 bridge against Fast DDS (issue 21): a real-time session on loopback, the peer's
# samples against events.jsonl, its override and head poses; the bridge off starts nothing.
eyecontact_test(test_ros2_interop
  SOURCES test_ros2_interop.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS threaded integration
  TIMEOUT 300
  COST 20
  # Both cases run real-time daemons (two at once for the thread and socket count): they take
  # the realtime lock, so they never load the machine under another real-time case.
  REALTIME_CASES "Ros2Interop.*")
target_compile_definitions(test_ros2_interop PRIVATE EYECONTACTD_PATH="$<TARGET_FILE:eyecontactd>"
                           FASTDDS_PEER_PATH="$<TARGET_FILE:fastdds_peer>"
                           EYECONTACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(EYECONTACT_SANITIZE)
  target_compile_definitions(test_ros2_interop PRIVATE EYECONTACT_SLOW_BUILD=1)
endif()
add_dependencies(test_ros2_interop eyecontactd fastdds_peer)
