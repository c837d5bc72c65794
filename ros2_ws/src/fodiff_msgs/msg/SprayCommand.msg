# A robot's spray over the step [t_k, t_{k+1}] (published by actuator_<id>, consumed by the field).

std_msgs/Header header     # stamp = simulated time t_k; frame_id = "map"
uint64 step                # k: the command applies while the field advances from t_k to t_{k+1}
uint32 robot_id            # robot index, 0-based
geometry_msgs/Point position   # where the robot sprays: l_i(t_k), unit-square coordinates
float64 rate               # u_s,i of eq. (26), amount per s; <= 0 (spray only neutralises)
