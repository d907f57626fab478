# An operator override sent to the daemon (topic /eyecontact/override): what SIGUSR1 and SIGUSR2
# and the console's buttons do. Recorded as an `operator` record with source "ros2".
string action             # "next" (skip to the next action) or "abort" (end the episode)
