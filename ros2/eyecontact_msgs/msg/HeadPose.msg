# The person's head (HDTM): the `head` record of events.jsonl.
std_msgs/Header header    # frame_id "room"
bool visible              # false: no head seen; the other fields are 0 (the quaternion: identity)
geometry_msgs/Pose pose   # head position, orientation from yaw, pitch, roll
float64 yaw_rad
float64 pitch_rad
float64 roll_rad
float64 confidence        # 0 .. 1
