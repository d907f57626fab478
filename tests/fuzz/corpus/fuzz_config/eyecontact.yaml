# eyecontact — configuration for the robot PC (installed as /etc/eyecontact/eyecontact.yaml).
# Every key is optional; a missing key keeps the default shown here. Unknown keys, wrong types
# and out-of-range values stop the daemon with the file, line, column, key and what is allowed.
# Angles are in degrees here (radians inside the daemon); lengths in metres; times in seconds.
# Command-line flags override: --condition, --participant, --log-dir, --duration, --seed,
# --situation, --log-level.

session:                  # one experiment session (paper §6.3)
  condition: M4           # M1 | M2 | M3 | M4: the study condition (method ladder)
  participant: P00        # participant id written into session_start
  log_dir: /var/log/eyecontact   # session folders <log_dir>/<session-id>/ are made here
                                 # (under systemd, $LOGS_DIRECTORY wins when --log-dir is absent)
  duration_s: 120         # 0.1 … 86400: session length (paper: about 120 s)
  observe_s: 60           # 0 … 86400: silent tracking before the first episode (paper: 60 s)

loop:                     # the central state-machine tick
  rate_hz: 30             # 1 … 1000: tick rate (paper §4.2: 30 frames/s)
  realtime_priority: 40   # 0 … 99: SCHED_FIFO priority of the loop thread; 0 = do not ask.
                          # Refused without CAP_SYS_NICE / LimitRTPRIO: one warning, then it runs on.
  lock_memory: true       # mlockall() so no page fault stalls the tick; refused = one warning
  overrun_warn_interval_s: 5   # 0.1 … 3600: at most one overrun warning per interval

queues:                   # capacities of the hand-offs between threads, fixed at start-up
  scans: 8                # 2 … 1024: laser scans, laser-capture -> particle-filter
  bodies: 16              # 2 … 1024: body estimates, particle-filter -> srm
  heads: 64               # 2 … 1024: head observations, camera-capture -> srm
  ptu_commands: 16        # 2 … 1024: PTU commands, loop -> ptu-driver

record:                   # the experiment record <session>/events.jsonl
  queue_capacity: 4096    # 64 … 65535: records buffered for the writer thread
  fsync_interval_s: 1     # 0 … 60: fdatasync at most this often (0 = after every record);
                          # every record is handed to the kernel at once either way

logging:                  # the operator log (stderr / journal, and operator.log)
  level: info             # trace|debug|info|warn|error|critical|off, or per logger:
                          # "info,laser=debug". Loggers: core loop record laser ptu camera body
                          # head srm fsm eyes speech sim control. SPDLOG_LEVEL, then
                          # --log-level, override this.
  to_file: true           # also write operator.log into the session folder

frames:                   # device poses in the room frame: x forward from the laser, y left,
                          # yaw counter-clockwise from x (core/geometry.hpp)
  laser:     {x_m: 0.0, y_m: 0.0, yaw_deg: 0}        # URG-04LX scan centre
  laser_height_m: 1.2                                # scan plane at shoulder height
  camera:    {x_m: 1.5, y_m: 0.0, yaw_deg: 180}      # person-facing camera
  camera_height_m: 1.2
  robot_head: {x_m: 1.5, y_m: 1.0, yaw_deg: 180}     # pan axis of the moving head; yaw = pan 0
  robot_head_height_m: 1.2
  forehead_camera: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}  # relative to the head's pan frame

sim:                      # used only with --sim
  seed: 1                 # 0 … 2^63-1: the same seed gives the same session
  situation: NPFOV        # CFOV | NPFOV | FPFOV | OFOV: what the virtual participant attends to
