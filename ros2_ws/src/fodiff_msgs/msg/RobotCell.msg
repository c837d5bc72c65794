# One robot's Voronoi cell, as seen by the coordinator at t_k (nested in CoverageState).

uint32 robot_id                 # robot index, 0-based
geometry_msgs/Point centroid    # desired position lbar_i (eq. 13), refreshed every cvt_period
float64 mass                    # M_Vi (eq. 12): amount of pollutant in the cell (amount units)
float64 mean_concentration      # phibar_i (section 4.5): mean over cell ∩ sensing disc, in the
                                # controller's unit (nodal amount h^2 phi by default, see `unit`)
float64[] polygon               # the cell clipped to the unit square, counter-clockwise, as
                                # vertex coordinates x0, y0, x1, y1, ... (a flat array: every
                                # subscriber decodes it each step, and Point[] costs a Python
                                # object per vertex); empty for a robot with no cell
