"""Open-loop motion: robots following given paths instead of the CVT's centroids.

``WaypointPath`` (waypoints with times, linear between), ``CirclePath`` and ``LinePath``
(the closed-form paths of eq. 29); ``fodiff_core.scenario.robot_path`` builds a robot's
path from the ``motion.*`` keys.
"""

from fodiff_core.openloop.curves import CirclePath, LinePath
from fodiff_core.openloop.path import OpenLoopPath, Point, first_exit
from fodiff_core.openloop.waypoints import WaypointPath

__all__ = ["CirclePath", "LinePath", "OpenLoopPath", "Point", "WaypointPath", "first_exit"]
