# One finished eye-contact episode: the `episode` record of events.jsonl.
std_msgs/Header header
string outcome            # success, failure, aborted, ...
string method             # M1 .. M4
string situation          # the situation the episode began in
string[] actions          # the actions tried, in order
string response_action    # the action the person answered; empty: none
float64 response_latency_s  # NaN: no response
float64 gaze_time_s       # NaN: no gaze
bool gaze_censored        # the gaze was still on when the session ended
