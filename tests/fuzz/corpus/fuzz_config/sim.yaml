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

sim:
  seed: 1
  situation: NPFOV
