#pragma once
// SIGTERM / SIGINT end the session: the handler only stores the signal number in a lock-free
// atomic (async-signal-safe) and raises the stop flag the loop checks before every tick. SIGPIPE
// is ignored (a vanished socket peer is an error value, not a death).

#include <atomic>
#include <cstdint>
#include <string_view>

#include "eyecontact/behaviour/fsm.hpp"

namespace eyecontact {

// The operator's control interface (issue 6): SIGUSR1 = force the next action (skip the rest of
// the running action or wait), SIGUSR2 = abort the episode. `systemctl kill -s SIGUSR1
// eyecontactd` or `kill -USR2 PID`. Installed with the stop signals.
// The operator console (docs/console.md) raises the same override: POST /api/override; so does
// the ROS 2 bridge (docs/ros2.md): /eyecontact/override.
enum class OverrideSource : std::uint8_t { kSignal, kConsole, kRos2 };
std::string_view to_string(OverrideSource s);
struct OperatorRequest {
  OperatorOverride op = OperatorOverride::kNone;
  OverrideSource source = OverrideSource::kSignal;
};
// The override raised since the last call (abort wins over force-next; of two of one kind the
// first one's source is kept), then cleared. Lock-free; the loop takes it once a tick.
OperatorRequest take_operator_request();
OperatorOverride take_operator_override();
// What a signal handler does, from any thread (the console's).
void raise_operator_override(OperatorOverride op, OverrideSource source);

void install_stop_signals();
// The flag raised by SIGTERM/SIGINT (and by request_stop()).
std::atomic<bool>& stop_flag();
// The signal that raised it, or 0.
int stop_signal();
void request_stop();
// Clears the flag (tests run several sessions in one process).
void reset_stop();

}  // namespace eyecontact
