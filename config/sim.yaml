# eyecontact — the embedded default for simulation (`eyecontactd --sim`). Compiled into the
# binary, so the daemon runs anywhere without it; pass --config to use an edited copy.
# Same keys as config/eyecontact.yaml (documented there); this file lists only what differs
# from the robot PC and what a student is likely to change.

session:
  condition: M4
  participant: SIM
  log_dir: sessions       # relative to the working directory
  duration_s: 120
  observe_s: 60

loop:
  rate_hz: 30
  realtime_priority: 0    # a simulation on a laptop does not need SCHED_FIFO
  lock_memory: false

logging:
  level: info
  to_file: true

vision:
  source: none            # no camera in simulation; udp takes head poses from a simulator
  udp:
    bind: 127.0.0.1
    port: 5005
  fdm:
    device: none

output:
  eyes:
    display: none         # headless; the eye frames can still be recorded
    record_video: false   # true writes <session>/eyes.avi
  speech:
    playback: false       # WAV files only (speech-NNN.wav in the session folder)

# The virtual room (paper §6.2, figure 7): the participant sits at sim.person facing the laser
# and camera tripod; the moving head (MR) stands at their right, 70° from straight ahead, the
# static one (SR) at their left; the paintings are listed under sim.paintings
# (config/eyecontact.yaml documents every key).
body:
  particles: 200          # the most per person (the robot's config: 600). The seated participant
                          # is tracked to ≈ 8 mm / 3° RMS with 200 as with 600 (docs/tracking.md),
                          # at half the CPU: a study is 192 sessions

frames:
  camera:     {x_m: 0.1, y_m: 0.0, yaw_deg: 0}      # on the laser's tripod, facing the seat
  robot_head: {x_m: 0.79, y_m: 1.13, yaw_deg: 180}  # MR; pan zero looks away from the person

sim:
  seed: 1
  ptu_step_mode: full     # like the paper's head (Table 1: 300°/s); half tops out at 149°/s
  ptu_accel_deg_s2: 2000  # the emulated unit's saved ramp: HS's 60° swing cruises at 240°/s
  situation: NPFOV        # CFOV | NPFOV | FPFOV | OFOV: the painting group attended to
  person: {x_m: 1.2, y_m: 0.0, yaw_deg: 180}        # the seat, facing the tripod
  static_head: {x_m: 0.79, y_m: -1.13, yaw_deg: 0}  # SR, in the left monocular field
  paintings:              # bearings from the seat, counter-clockwise (the person's left > 0)
    distance_m: 2.0
    height_m: 1.25
    p1_deg: -67           # CFOV: next to MR
    p2_deg: -35           # NPFOV
    p3_deg: -10           # NPFOV
    p4_deg: 6             # FPFOV
    p5_deg: 14            # FPFOV
    p6_deg: 75            # OFOV: the body turns away from MR
    p7_deg: 100           # OFOV: beyond the camera's ±90°
  participant:
    dwell_mean_s: 4.0
    latency_mean_s: 1.0
    gaze_mean_s: 1.1
    gaze_blink_mean_s: 2.5
  head_tracker:
    noise_deg: 3.0
    lost_beyond_deg: 90
