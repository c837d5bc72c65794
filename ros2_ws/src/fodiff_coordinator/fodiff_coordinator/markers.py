"""The coverage as a visualization_msgs/MarkerArray: cells, robots, centroids, trajectories.

Namespaces: ``cells`` (LINE_STRIP, the clipped Voronoi polygon of each robot, red), ``robots``
(SPHERE at the position the cell was computed for, blue; the polygon's generator),
``centroids`` (SPHERE at the desired position, red) and ``trajectories`` (LINE_STRIP of the
robot's positions so far, blue), ids = robot ids, frame ``map``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping

from fodiff_core.system import CoverageSnapshot
from fodiff_ros.convert import stamp
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

_RED = ColorRGBA(r=0.9, g=0.1, b=0.1, a=1.0)
_BLUE = ColorRGBA(r=0.1, g=0.3, b=0.9, a=1.0)
TRAIL_EVERY = 10  # steps between two points of a trajectory
TRAIL_POINTS = 1000  # points a trajectory keeps (the newest)


class Trails:
    """Every robot's positions, one every TRAIL_EVERY steps, for the trajectory markers."""

    def __init__(self) -> None:
        self.points: dict[int, deque[tuple[float, float]]] = {}

    def add(self, step: int, positions: Mapping[int, tuple[float, float]]) -> None:
        """The robots' ``positions`` at ``step`` (kept if ``step`` is a multiple of TRAIL_EVERY)."""
        if step % TRAIL_EVERY == 0:
            for robot_id, (x, y) in positions.items():
                self.points.setdefault(robot_id, deque(maxlen=TRAIL_POINTS)).append((x, y))


def _marker(
    snapshot: CoverageSnapshot, dt_ns: int, namespace: str, ident: int, kind: int
) -> Marker:
    marker = Marker()
    stamp(marker.header, snapshot.step, dt_ns)
    marker.ns, marker.id, marker.type, marker.action = namespace, ident, kind, Marker.ADD
    marker.pose.orientation.w = 1.0
    return marker


def coverage_markers(
    snapshot: CoverageSnapshot,
    positions: Mapping[int, tuple[float, float]],
    dt_ns: int,
    trails: Trails,
) -> MarkerArray:
    """Markers of every cell of ``snapshot``, whose robots stood at ``positions``, and of
    the robots' ``trails`` up to there."""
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
        trajectory = _marker(snapshot, dt_ns, "trajectories", cell.robot_id, Marker.LINE_STRIP)
        trail = list(trails.points.get(cell.robot_id, ()))
        if not trail or trail[-1] != positions[cell.robot_id]:
            trail.append(positions[cell.robot_id])  # up to where the robot is now
        trajectory.points = [Point(x=x, y=y) for x, y in trail]
        trajectory.scale.x = 0.003
        trajectory.color = _BLUE
        markers += [outline, centroid, robot, trajectory]
    return MarkerArray(markers=markers)
