# One robot's kinematic state at simulated time t_k (published by actuator_<id>).

std_msgs/Header header     # stamp = simulated time t_k; frame_id = "map"
uint64 step                # k, so that t_k = k * dt
uint32 robot_id            # robot index, 0-based
geometry_msgs/Point position   # l_i(t_k), unit-square coordinates (z = 0)
geometry_msgs/Vector3 velocity # dl_i/dt at t_k, unit lengths per s (z = 0)
float64 sprayed            # neutraliser sprayed so far (amount units)
