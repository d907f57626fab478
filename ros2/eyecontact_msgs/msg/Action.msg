# An attention-capture action starting or ending: the `action` record of events.jsonl.
std_msgs/Header header
uint32 seq                # the command's sequence number
string action             # HT, HS, RT, BLINK, AWAY
string phase              # start or end
