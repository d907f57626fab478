# A transition of the eye-contact state machine: the `state` record of events.jsonl.
std_msgs/Header header
string from_state         # IDLE, OBSERVE, ACT, WAIT_RESPONSE, ... (docs/daemon.md)
string to_state
