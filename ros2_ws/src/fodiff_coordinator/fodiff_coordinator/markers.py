"""The coverage as a visualization_msgs/MarkerArray: cells, robots, centroids.

Namespaces: ``cells`` (LINE_STRIP, the clipped Voronoi polygon of each robot, red), ``robots``
(SPHERE at the position the cell was computed for, blue; the polygon's generator) and
``centroids`` (SPHERE at the desired position, red), ids = robot ids, frame ``map``.
"""

from __future__ import annotations

from collections.abc import Mapping

from fodiff_core.system import CoverageSnapshot
from fodiff_ros.convert import stamp
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

_RED = ColorRGBA(r=0.9, g=0.1, b=0.1, a=1.0)
_BLUE = ColorRGBA(r=0.1, g=0.3, b=0.9, a=1.0)


def _marker(
    snapshot: CoverageSnapshot, dt_ns: int, namespace: str, ident: int, kind: int
) -> Marker:
    marker = Marker()
    stamp(marker.header, snapshot.step, dt_ns)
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
        corners = [Point(x=x, y=y) for x, y in cell.polygon.tolist()]
        outline.points = [*corners, corners[0]] if corners else []
        outline.scale.x = 0.005
        outline.color = _RED
        centroid = _marker(snapshot, dt_ns, "centroids", cell.robot_id, Marker.SPHERE)
        centroid.pose.position.x, centroid.pose.position.y = cell.centroid
        centroid.scale.x = centroid.scale.y = centroid.scale.z = 0.03
        centroid.color = _RED
        robot = _marker(snapshot, dt_ns, "robots", cell.robot_id, Marker.SPHERE)
        robot.pose.position.x, robot.pose.position.y = positions[cell.robot_id]
        robot.scale.x = robot.scale.y = robot.scale.z = 0.04
        robot.color = _BLUE
        markers += [outline, centroid, robot]
    return MarkerArray(markers=markers)
