# runtime: the threads, the 30 Hz loop, the session's wiring behind the Rig seam (rig.hpp), the
# robot's rig, signals and systemd notification. Nothing of the simulation (sim builds on this).
eyecontact_module(runtime
  SOURCES behaviour_shell.cpp console_feed.cpp daemon.cpp daemon_tick.cpp device_drivers.cpp pipeline.cpp realtime.cpp
          robot_rig.cpp session.cpp signals.cpp systemd_notify.cpp tick_loop.cpp
  DEPENDS eyecontact::core eyecontact::devices eyecontact::tracking eyecontact::vision
          eyecontact::behaviour eyecontact::output eyecontact::console eyecontact::ros2_dds
          PkgConfig::SYSTEMD)
