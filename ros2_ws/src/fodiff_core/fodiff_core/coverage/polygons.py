"""Exact Voronoi cells (eq. 11) clipped to the unit square, as counter-clockwise polygons.

Cell i is the unit square cut by the half-plane ``{l : |l - l_i| <= |l - l_j|}`` of other
robots j, one convex clip each. Only robots that can cut the cell are used, nearest first:
the bisector of a robot at distance d lies d / 2 from robot i, so once d exceeds twice the
distance to the cell's farthest vertex no farther robot can cut it. A cell thus sees its few
neighbours (about six), not all m - 1 robots: the polygons of m robots cost O(m) clips,
in plain floats (a cell has a handful of vertices, where numpy's per-call cost dominates).
Conventions:

* Coincident robots: the lowest index owns the cell; a robot equal to a lower-index robot
  gets an empty ``(0, 2)`` polygon (as in ``partition``, which gives it no sensor).
  Coincidence means equal coordinates. Distinct robots closer than about 1e-12 are
  resolved only at rounding level: the sliver between them may vanish from the polygons
  while ``partition``, comparing rounded squared distances, gives the sensors to either.
* Collinear robots, one or two robots and robots on the boundary need no special case.
* Vertices within ``_EPS`` (1e-12) of a cutting line count as on it, so no sliver vertex
  appears where three or more cells meet.
* A robot outside the square may own an empty polygon; a robot in the closed square always
  lies inside or on its polygon.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from fodiff_core.coverage.validation import as_positions

FloatArray = npt.NDArray[np.float64]
Point = tuple[float, float]

_EPS = 1e-12
_SQUARE: list[Point] = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]


def _clip(polygon: list[Point], normal: Point, offset: float) -> list[Point]:
    """Part of the convex CCW ``polygon`` where ``normal . l <= offset`` (|normal| = 1).

    Returns ``polygon`` itself when the line does not cut it.
    """
    nx, ny = normal
    side = [px * nx + py * ny - offset for px, py in polygon]
    if max(side) <= _EPS:
        return polygon
    clipped: list[Point] = []
    count = len(polygon)
    for k in range(count):
        here, there = side[k], side[(k + 1) % count]
        if here <= _EPS:
            clipped.append(polygon[k])
        if (here < -_EPS and there > _EPS) or (here > _EPS and there < -_EPS):
            (ax, ay), (bx, by) = polygon[k], polygon[(k + 1) % count]
            fraction = here / (here - there)
            clipped.append((ax + fraction * (bx - ax), ay + fraction * (by - ay)))
    return clipped


def _reach(polygon: list[Point], here: Point) -> float:
    """Distance from ``here`` to the farthest vertex of ``polygon``."""
    px, py = here
    return max(math.hypot(x - px, y - py) for x, y in polygon)


def _cell(robots: list[Point], i: int, nearest: list[int], distance: list[float]) -> FloatArray:
    """Cell of robot ``i``; ``nearest`` orders the others by ``distance`` from it."""
    here = robots[i]
    if robots.index(here) < i:
        return np.empty((0, 2))
    px, py = here
    polygon = _SQUARE
    reach = _reach(polygon, here)
    for j in nearest:
        length = distance[j]
        if length > 2.0 * (reach + 2 * _EPS):  # this bisector and all farther ones miss
            break
        if length == 0.0:  # coincident: no bisector
            continue
        qx, qy = robots[j]
        nx, ny = (qx - px) / length, (qy - py) / length
        # bisector of l_i and l_j: normal . l <= normal . (l_i + l_j) / 2   (eq. 11)
        clipped = _clip(polygon, (nx, ny), (nx * (px + qx) + ny * (py + qy)) / 2.0)
        if clipped is not polygon:
            if len(clipped) < 3:
                return np.empty((0, 2))
            polygon, reach = clipped, _reach(clipped, here)
    return np.array(polygon, dtype=np.float64)


def cell_polygons(robots: npt.ArrayLike) -> list[FloatArray]:
    """Voronoi cell of each robot clipped to [0, 1]^2, as a ``(K, 2)`` CCW array.

    Args:
        robots: ``(m, 2)`` robot positions, ``m >= 1``.

    Returns:
        One polygon per robot, in robot order; ``(0, 2)`` for an empty cell.
    """
    positions = as_positions("robots", robots)
    towards = positions[np.newaxis, :, :] - positions[:, np.newaxis, :]  # [i, j] = l_j - l_i
    length = np.hypot(towards[..., 0], towards[..., 1])
    np.fill_diagonal(length, np.inf)  # a robot never cuts its own cell
    order = np.argsort(length, axis=1, kind="stable")[:, :-1].tolist()
    distance = length.tolist()
    points = [(float(x), float(y)) for x, y in positions.tolist()]
    return [_cell(points, i, order[i], distance[i]) for i in range(len(points))]
