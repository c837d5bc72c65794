# The coordinator's partition of the sensors among the robots at simulated time t_k.

std_msgs/Header header     # stamp = simulated time t_k; frame_id = "map"
uint64 step                # k, so that t_k = k * dt
bool centroids_refreshed   # true on coverage steps (Lloyd update of the centroids at t_k)
string unit                # unit of mean_concentration: "nodal" (h^2 phi) or "density" (phi)
RobotCell[] cells          # one per live robot, in increasing robot_id
