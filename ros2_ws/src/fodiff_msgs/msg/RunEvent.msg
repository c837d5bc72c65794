# A fault of the run, as a node saw it: a robot lost or rejoined, or messages refused
# (published on /events by the field and the coordinator; recorded in the bag).

uint8 LOST = 0       # robot_id is missing from step on (the node stops waiting for it)
uint8 REJOINED = 1   # robot_id takes part again from step on (restarted, fresh memory)
uint8 REFUSED = 2    # count messages on topic refused so far (malformed, or an impostor)

std_msgs/Header header     # stamp = simulated time t_step; frame_id = "map"
uint8 kind                 # LOST, REJOINED or REFUSED
string node                # the node that reports it
int32 robot_id             # the robot concerned; -1 for none
uint64 step                # the step it takes effect at (for REFUSED: the node's step)
string topic               # REFUSED: the topic of the refused messages
uint32 count               # REFUSED: messages refused on topic so far
string detail              # one line for a human
