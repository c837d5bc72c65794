"""Open-loop motion: robots following given paths instead of the CVT's centroids."""

from fodiff_core.openloop.waypoints import WaypointPath

__all__ = ["WaypointPath"]
