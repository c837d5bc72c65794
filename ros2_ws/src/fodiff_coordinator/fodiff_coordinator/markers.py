"""The coverage as a visualization_msgs/MarkerArray: cells, robots, centroids.

Namespaces: ``cells`` (LINE_STRIP, the clipped Voronoi polygon of each robot, red), ``robots``
(SPHERE at the position the cell was computed for, blue; the polygon's generator) and
``centroids`` (SPHERE at the desired position, red), ids = robot ids, frame ``map``.
"""

from __future__ import annotations

from collections.abc import Mapping

from fodiff_core.system import CoverageSnapshot
from fodiff_ros.convert import FRAME_ID, sim_time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

_RED = ColorRGBA(r=0.9, g=0.1, b=0.1, a=1.0)
_BLUE = ColorRGBA(r=0.1, g=0.3, b=0.9, a=1.0)


def _marker(
    snapshot: CoverageSnapshot, dt_ns: int, namespace: str, ident: int, kind: int
) -> Marker:
    marker = Marker()
    marker.header.stamp = sim_time(snapshot.step, dt_ns)
    marker.header.frame_id = FRAME_ID
    marker.ns, marker.id, marker.type, marker.action = namespace, ident, kind, Marker.ADD
    marker.pose.orientation.w = 1.0
    return marker


def coverage_markers(
    snapshot: CoverageSnapshot, positions: Mapping[int, tuple[float, float]], dt_ns: int
) -> MarkerArray:
    """Markers of every cell of ``snapshot``, whose robots stood at ``positions``."""
    markers = []
    for cell in snapshot.cells:
        outline = _marker(snapshot, dt_ns, "cells", cell.robot_id, Marker.LINE_STRIP)
        corners = [Point(x=float(x), y=float(y)) for x, y in cell.polygon.tolist()]
        outline.points = [*corners, corners[0]] if corners else []
        outline.scale.x = 0.005
        outline.color = _RED
        centroid = _marker(snapshot, dt_ns, "centroids", cell.robot_id, Marker.SPHERE)
        centroid.pose.position = Point(x=cell.centroid[0], y=cell.centroid[1])
        centroid.scale.x = centroid.scale.y = centroid.scale.z = 0.03
        centroid.color = _RED
        robot = _marker(snapshot, dt_ns, "robots", cell.robot_id, Marker.SPHERE)
        x, y = positions[cell.robot_id]
        robot.pose.position = Point(x=x, y=y)
        robot.scale.x = robot.scale.y = robot.scale.z = 0.04
        robot.color = _BLUE
        markers += [outline, centroid, robot]
    return MarkerArray(markers=markers)
