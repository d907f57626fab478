# The situation the SRM recognised: the `situation` record of events.jsonl.
std_msgs/Header header
string situation          # CFOV, NPFOV, FPFOV, OFOV or UNKNOWN
float64 alpha_rad         # the three angles of the paper's rules; NaN when not known
float64 beta_rad
float64 theta_rad
