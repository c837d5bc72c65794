# The tempered anomalous diffusion field at simulated time t_k (published by the field node).
# Units: lengths in the unit square's units (dimensionless, domain [0,1]x[0,1]); time in s;
# concentration phi in amount per unit area ("density"); amount = integral of phi over the square.

std_msgs/Header header     # stamp = simulated time t_k; frame_id = "map"
uint64 step                # k, so that t_k = k * dt

# Sensor grid: the interior nodes of the (nx x ny)-subdivision grid, (nx-1) x (ny-1) sensors.
uint32 nx                  # subdivisions along x (30 in the paper)
uint32 ny                  # subdivisions along y (30 in the paper)
float64 x_min              # extent of the domain [x_min, x_max] x [y_min, y_max]
float64 x_max
float64 y_min
float64 y_max
float64[] concentration    # phi at the sensors, row-major: index = j*(nx-1) + i, sensor (i, j) at
                           # x = x_min + (i+1)(x_max-x_min)/nx, y = y_min + (j+1)(y_max-y_min)/ny

# Metrics of the whole field (all nodes, trapezoid weights w_ij).
float64 amount             # sum w_ij phi_ij: integral of phi over the square (amount units)
float64 l2_norm_nodal      # Euclidean norm of the nodal amounts w_ij phi_ij (the paper's "state L2 norm")
float64 l2_norm            # true L2 norm sqrt(sum w_ij phi_ij^2)
float64 peak               # max phi (density units)
float64 wasted             # cumulative neutraliser that found nothing to neutralise (amount units)
