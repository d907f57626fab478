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
  lock_memory: true       # mlockall() so no page is paged out under the tick: what the daemon
                          # touches is locked as it comes in (MCL_ONFAULT), its own code and the
                          # loop's stack at once (docs/architecture.md); refused = one warning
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
                          # "info,laser=debug". Loggers: core loop record laser ptu camera head
                          # fdm body srm fsm eyes speech sim ros2. SPDLOG_LEVEL, then
                          # --log-level, override this.
  to_file: true           # also write operator.log into the session folder

console:                  # the operator console in a browser (docs/console.md)
  bind: none              # none (off), PORT (on 127.0.0.1) or ADDRESS:PORT (IPv4; 0.0.0.0 for
                          # every interface); PORT 0 takes any free port. The URL with its
                          # access token goes to stderr and <session>/console.url.
                          # --console overrides this.

ros2:                     # the ROS 2 DDS bridge (docs/ros2.md): /scan, /tf, bodies, head pose,
                          # situation, state machine, actions, episodes as ROS 2 topics; operator
                          # overrides (and, with vision.source: ros2, head poses) from ROS 2
  enabled: false          # false: nothing DDS is started (no thread, no socket)
  domain_id: 0            # ROS_DOMAIN_ID of the ROS 2 graph, 0 … 232 (UDP ports 7400 + 250 × id …)
  namespace: /            # ROS 2 namespace of the topics: / → /scan, /robot1 → /robot1/scan
  interface: auto         # network interface for DDS: a name (eth0, lo), its IPv4 address, or auto
  peers: none             # none: multicast discovery on the interface; or the ROS 2 machines'
                          # IPv4 addresses, comma-separated (unicast discovery, what the
                          # service's IP policy can allow: `eyecontact service-network`)

frames:                   # device poses in the room frame: x forward from the laser, y left,
                          # yaw counter-clockwise from x (core/geometry.hpp)
  laser:     {x_m: 0.0, y_m: 0.0, yaw_deg: 0}        # URG-04LX scan centre
  laser_height_m: 1.2                                # scan plane at shoulder height
  camera:    {x_m: 0.1, y_m: 0.0, yaw_deg: 0}        # person-facing camera, on the laser's tripod
  camera_height_m: 1.2
  robot_head: {x_m: 0.79, y_m: 1.13, yaw_deg: 180}   # pan axis of the moving head; yaw = pan 0
  robot_head_height_m: 1.2
  forehead_camera: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}  # relative to the head's pan frame

devices:                  # the serial devices; with --sim the daemon makes emulators instead
  laser:
    port: /dev/eyecontact-laser   # absolute path, none (disabled), or tcp:HOST:PORT (Ethernet)
    baud: 115200                  # 1200 … 921600 (USB models ignore it; RS-232 default 19200)
  ptu:
    port: /dev/eyecontact-ptu     # absolute path or none
    baud: 9600                    # 1200 … 921600: the PTU-D46 factory rate is 9600
    accel_deg_s2: 0               # 0 … 100000: acceleration set on both axes at bring-up
                                  # (PA/TA); 0 = keep the unit's (factory 2000 pos/s², which is
                                  # 103°/s² in half step). The unit's answer is checked.
    base_speed_deg_s: 0           # 0 … 300: start/stop speed set at bring-up (PB/TB); 0 = keep
                                  # the unit's (factory 1000 pos/s = 51°/s in half step).
                                  # At each bring-up the daemon checks what HT, HS and AWAY can
                                  # reach with the unit's figures (resolution, PU, PB, PA), warns
                                  # for each it cannot, and writes them into session_start.
  capture: true           # keep laser.scip (the exact bytes the laser sent) and ptu.log

body:                     # body tracking (BTM, paper §4.2): ellipse model + particle filter
  tracking_distance_m: 3.0      # 0.5 … 5.6: scan points farther away are ignored (paper: 3 m)
  shoulder_semi_axis_m: 0.23    # 0.1 … 0.5: half the shoulder width of an adult
  depth_semi_axis_m: 0.12       # 0.05 … 0.4: half the chest depth
  sigma_d_m: 0.03               # 0.005 … 0.5: the track's confidence alpha = exp(-d_max^2 / sigma_d_m^2)
  particles: 600                # 20 … 10000: the most per tracked person (KLD-sampling uses 100 … this many)
  max_tracks: 2                 # 1 … 2 (paper Table 1: two people)
  birth_scans: 3                # 1 … 100 consistent scans before a track is born
  death_misses: 10              # 1 … 1000 missed scans before it ends (10 = 1 s at 10 Hz)
  max_turn_rate_deg_s: 120      # 1 … 720: bodies turn no faster (keeps front and back apart)

vision:                   # head pose (HDTM) and frontal faces (FDM), issue 5; docs/vision.md
  source: camera          # camera | udp | ros2 | none: where head observations come from
                          # (ros2: geometry_msgs/PoseStamped on /eyecontact/head_pose_in,
                          # frame room; needs ros2.enabled, docs/ros2.md)
  camera:                 # the person-facing camera; its pose in the room is frames.camera
    device: /dev/video0   # V4L2 device, camera index (0), video file, image pattern (img/%04d.png),
                          # network stream (http://HOST[:PORT]/…, rtsp://…), or none (no camera:
                          # no vision model is loaded for the head tracker)
    width_px: 640         # requested frame size
    height_px: 480
    fps: 30               # 1 … 240 (paper §4.2: 30 frames/s); also the pace of file playback
    hfov_deg: 60          # 10 … 170: horizontal field of view, used while fx_px is 0
    fx_px: 0              # calibrated intrinsics (cv::calibrateCamera); 0 = from hfov_deg
    fy_px: 0              # 0 = same as fx_px
    cx_px: 0              # principal point; 0 = image centre
    cy_px: 0
    pitch_deg: 0          # -90 … 90: camera tilt, positive up
    reconnect_interval_s: 1.0  # 0.05 … 60: how often a vanished camera is reopened
  detector: blazeface     # blazeface | haar | lbp (haar/lbp: the paper's cascades, slower)
  landmarks: dlib68       # dlib68 (fine; model trained on non-commercial data) | keypoints
                          # (BlazeFace's 6 keypoints only: Apache-2.0, coarse pose)
  profile_fallback: true  # look for a profile (coarse yaw ±70°) around a face that was lost
  far_face_search: true   # with BlazeFace: when the whole frame shows no face, the back model
                          # (made for smaller faces) looks for one, which the front model must
                          # find again up close (faces of 15-40 px: 2-3.5 m from a 60° camera)
  mirror_landmarks: true  # dlib68: average the fit with the mirrored face's (mirror-symmetric
                          # landmarks, 0-40 % less per-frame pose noise) for one more fit
                          # (≈3.5 ms a frame here)
  pose: pnp               # pnp (solvePnP on the mean face) | learned (a network that corrects
                          # the PnP angles, trained on rendered heads of one shape: better on
                          # them, not yet shown on people; docs/vision.md)
  models:                 # relative paths: this file's folder, cwd, $EYECONTACT_MODEL_DIR,
                          # <prefix>/share/eyecontact (installed), then the source tree
    blazeface: models/blazeface/face_detection_front_128x128_barracuda.onnx  # tools/fetch-models
    blazeface_back: models/blazeface/face_detection_back_256x256_barracuda.onnx  # far_face_search
    dlib68: /usr/share/dlib/shape_predictor_68_face_landmarks.dat            # libdlib-data
    haar: /usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml   # opencv-data
    lbp: /usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml
    profile: /usr/share/opencv4/haarcascades/haarcascade_profileface.xml
  score_threshold: 0.75   # 0.05 … 0.999: BlazeFace score threshold (MediaPipe: 0.75)
  min_face_px: 40         # 12 … 2000: smallest face box (one down to half of it must be found again up close)
  roi_scale: 2.0          # 1.2 … 5: while tracking, search this many face boxes around the last
  hold_frames: 3          # 0 … 300: a lost head is held this many frames, then "not visible"
  wide_yaw_deg: 45        # 10 … 90: beyond this |yaw| the 68-point pose is reported coarse
  filter_min_cutoff_hz: 1.5  # One-Euro filter on the pose: cut-off at rest (lower = smoother)
  filter_beta: 0.3        # … and its speed coefficient (higher = less lag when moving)
  udp:                    # vision.source: udp — head-pose datagrams (format: docs/vision.md)
    bind: 127.0.0.1       # IPv4 address; loopback = only trackers on this machine
    port: 5005            # 1 … 65535
    allow_from: 127.0.0.1 # the trackers that may send: IPv4 addresses or prefixes, comma-
                          # separated (10.0.0.7, 192.168.1.0/24); datagrams from any other
                          # source are dropped with a warning. A tracker on another PC needs its
                          # address here, bind set to an address it can reach (or 0.0.0.0), and,
                          # under systemd, `eyecontact service-network`'s drop-in
                          # (docs/operations.md, "The network")
  fdm:                    # "a face looks at me" on the forehead camera (paper §4.3)
    device: none          # forehead camera, as camera.device; none = FDM off. Must be
                          # another device than camera.device; if it cannot be opened at
                          # start-up the daemon refuses to start
    detector: blazeface   # blazeface (+ the pose thresholds below) | haar (the paper's) | lbp
    hfov_deg: 60          # forehead camera field of view
    max_yaw_deg: 15       # 1 … 90: frontal = |yaw| and |pitch| relative to the line of sight
    max_pitch_deg: 15     #   to the camera within these
    on_frames: 3          # 1 … 300: frontal frames in a row before "looks at me"
    off_frames: 3         # 1 … 300: other frames in a row before it ends

output:                   # the robot's eyes (EBM) and speech (RT), paper §4.3
  eyes:                   # CG eyes rendered for the projector on the mask
    display: ":0"         # X display of the full-screen eye window, or none (headless). An
                          # unavailable display is one warning, then the eyes run headless.
    width_px: 640         # 64 … 7680: frame size; set the projector's resolution
    height_px: 360        # 64 … 4320
    fps: 30               # 1 … 120: render rate of the eye thread
    record_video: true    # also record <session>/eyes.avi (MJPG, fps frames/s), headless too
    mirror: false         # mirror left-right (rear projection through the mask)
    max_eye_turn_deg: 90  # 1 … 90: gaze beyond this is clamped (paper Table 1: eye turn ±90°)
    blink_rate_hz: 1.0    # 0.2 … 5: blinks per second while blinking (paper Table 1: 1/s)
    blink_duration_s: 3.0 # 0.1 … 60: one BLINK action (paper §6.4: blinks "about 3s")
  speech:                 # the reference term, synthesised by espeak-ng
    text: excuse me       # what RT says (paper §4.3: "excuse me")
    voice: en-us          # espeak-ng voice (espeak-ng --voices lists them); unknown = refuse to start
    rate_wpm: 150         # 80 … 450: speaking rate, words per minute
    playback: true        # also play to the sound device; each utterance is always written to
                          # <session>/speech-NNN.wav. No sound device = one warning, WAV only.
    device: default       # ALSA PCM for playback (aplay -L lists them)

srm:                      # situation recognition (SRM, paper §4.2)
  cfov_alpha_max_deg: 10  # CFOV: |alpha| <= this (alpha: head direction vs. the robot, deg)
  npfov_alpha_max_deg: 70 # NPFOV: up to this
  fpfov_alpha_max_deg: 90 # FPFOV: up to this
  beta_max_deg: 10        # |beta| (pitch off the robot) allowed for the three above
  ofov_theta_min_deg: 90  # OFOV: the body turned away from the robot beyond this
  debounce_frames: 30     # 1 … 3000: frames a situation persists before it counts (paper: 30)
  head_timeout_s: 0.5     # older head observations count as not visible
  body_timeout_s: 0.5     # older body estimates count as absent

behaviour:                # the eye-contact state machine (ECM, paper §4.3, §6.4)
  methods_file: none      # YAML of extra or changed methods (docs/daemon.md); none = M1-M4
  response_wait_s: 4.0    # wait for a gaze crossing after each action (paper: about 4 s)
  action_timeout_s: 5.0   # an action without completion feedback ends after this
  ht_speed_deg_s: 120     # HT: head turn to the person (paper: 120 deg/s)
  hs_amplitude_deg: 30    # HS: shake +-30 deg around the facing direction …
  hs_speed_deg_s: 240     #   … at 240 deg/s (paper)
  away_speed_deg_s: 120   # AWAY: the turn to the rest direction after an episode
  rest_pan_deg: 0         # the rest direction, pan relative to frames.robot_head.yaw_deg
  arrive_tolerance_deg: 1.0   # a head motion's waypoint counts as reached within this
  gaze_end_timeout_s: 10  # the episode record waits at most this for the gaze to end
  fault_settle_s: 0.5     # after a device fault has cleared, the FSM and the head hold this long

sim:                      # used only with --sim
  seed: 1                 # 0 … 2^63-1: the same seed gives the same session
  situation: NPFOV        # CFOV | NPFOV | FPFOV | OFOV: what the virtual participant attends to
  camera: model           # model | rendered: the simulated cameras. model: pose-level (the head
                          # tracker's error process, the FDM's geometry); rendered: the
                          # participant's head drawn each frame from a packaged portrait, and
                          # the robot's real HDTM and FDM run on the images (docs/vision.md)
  person: {x_m: 1.2, y_m: 0.0, yaw_deg: 180}   # the participant's seat: position and the
                                               # direction the seated person faces
  static_head: {x_m: 0.79, y_m: -1.13, yaw_deg: 0}  # the static robot head (SR, paper §6.2)
  room_depth_m: 4.0       # 1 … 20: the emulated room's walls, along x
  room_width_m: 5.0       # 1 … 20: along y, centred on the laser
  homing_s: 0.5           # 0 … 60: the PTU emulator's power-up homing time
  ptu_step_mode: full     # full | half: the emulated PTU-D46-17's step mode. Full step is
                          # 370.29"/position and reaches 298°/s within the factory PU of
                          # 2902 pos/s (the paper's Table 1: 300°/s); half step, the factory
                          # mode, is 185.14"/position and tops out at 149°/s
  ptu_accel_deg_s2: 2000  # 1 … 100000: the emulated unit's acceleration at power-up (as a lab
                          # saves it on the unit with DS); with 2000 HS's 60° swing cruises at
                          # 240°/s for ≈ 150 ms. devices.ptu.accel_deg_s2 (not 0) overrides it
  paintings:              # P1–P7 on an arc around the seat, ~180° of the view (paper §6.2)
    distance_m: 2.0       # 0.5 … 10: from the participant's head
    height_m: 1.25        # 0.5 … 3: centre height, "just above the eye level"
    # bearings from the seat, -180 … 180 degrees, counter-clockwise from the direction the
    # seated person faces (their left > 0). With the moving head at their right (-70°, as in
    # config/sim.yaml) these give P1 CFOV, P2/P3 NPFOV, P4/P5 FPFOV, P6/P7 OFOV (§6.4a);
    # `--situation` makes the participant attend to the paintings of one situation.
    p1_deg: -67
    p2_deg: -35
    p3_deg: -10
    p4_deg: 6
    p5_deg: 14
    p6_deg: 75
    p7_deg: 100
  participant:            # the virtual participant (docs/simulation.md)
    eye_height_m: 1.2     # 0.5 … 2.5: seated eye height
    head_turn_max_deg: 45 # 0 … 120: head turn relative to the body; the body turns the rest
    head_speed_deg_s: 180 # 10 … 1000: head turn rate
    body_speed_deg_s: 60  # 5 … 720: body turn rate on the seat
    dwell_mean_s: 4.0     # time on one painting: N(mean, sd), at least dwell_min_s (seconds)
    dwell_sd_s: 1.5
    dwell_min_s: 1.0
    latency_mean_s: 1.0   # action onset → start of the turn toward the robot: N(mean, sd)
    latency_sd_s: 0.4     #   clipped to [min, max] (about 0.5–2 s)
    latency_min_s: 0.5
    latency_max_s: 2.0
    gaze_mean_s: 1.1      # gaze at the robot, no blink (paper Table 3, M3: mean 1.1, var 0.01)
    gaze_sd_s: 0.1
    gaze_blink_mean_s: 2.5  # … when the robot blinks during it (Table 3, M4: 2.51, var 0.13)
    gaze_blink_sd_s: 0.36
  response:               # 0 … 1: p(response | action, situation), each action given that the
                          # earlier ones failed (derived from the paper's Table 2); the situation
                          # is where the moving head is in the participant's visual field
    ht_cfov: 0.92
    ht_npfov: 0.84
    ht_fpfov: 0.08
    ht_ofov: 0.08
    hs_cfov: 1.0
    hs_npfov: 0.5
    hs_fpfov: 0.83
    hs_ofov: 0.09
    rt_cfov: 0.9          # no data in the paper (HS always succeeded in CFOV): assumed
    rt_npfov: 0.0
    rt_fpfov: 0.5
    rt_ofov: 0.9
    blink_cfov: 0.5       # BLINK as an attention action: no data in the paper, assumed
    blink_npfov: 0.1
    blink_fpfov: 0.0
    blink_ofov: 0.0
  head_tracker:           # the simulated head tracker (paper Table 1: within 3°, ±90° yaw)
    noise_deg: 3.0        # 0 … 45: σ of the yaw, pitch and roll errors
    noise_correlation_s: 0.3  # 0 … 60: the errors drift (Gauss–Markov); 0 = white per frame
    position_noise_m: 0.01    # 0 … 1: σ of the x, y, z errors
    lost_beyond_deg: 90   # 1 … 180: head yaw relative to the camera beyond which it is lost
