# One tracked person's body (the body tracker, BTM): the `body` record of events.jsonl.
std_msgs/Header header    # frame_id "room"; stamp: when the estimate was made
uint32 id                 # track id, stable while the person is tracked
geometry_msgs/Pose pose   # ellipse centre (z: the laser's height), orientation: θ about z
float64 theta_rad         # body orientation θ in the room frame
float64 distance_m        # from the laser
float64 confidence        # 0 .. 1
bool target               # the person the robot seeks eye contact with
