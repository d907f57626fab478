# runtime: the threads, the 30 Hz loop, the daemon wiring, signals and systemd notification.
eyecontact_module(runtime
  SOURCES behaviour.cpp daemon.cpp daemon_tick.cpp devices.cpp fault_injector.cpp pipeline.cpp realtime.cpp session.cpp signals.cpp sim_world.cpp systemd_notify.cpp tick_loop.cpp
  DEPENDS eyecontact::core eyecontact::devices eyecontact::tracking eyecontact::vision
          eyecontact::behaviour eyecontact::output eyecontact::sim PkgConfig::SYSTEMD)
