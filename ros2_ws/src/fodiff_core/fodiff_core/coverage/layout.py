"""Discrete CVT quantities over a fixed set of sensor points (sections 3.2, 4.1, 4.5).

The sensors partition among the robots by nearest robot (eq. 11, the discrete Voronoi
diagram of the original platform). Conventions the paper leaves open:

* Ties go to the lowest robot index; a robot coincident with a lower-index one owns no point.
* The CVT density is ``rho = max(phi, 0)`` (section 3.2 requires rho >= 0; with over-spraying
  phi may dip below 0). Mass (eq. 12), centroid (eq. 13) and the cost H (eq. 15) all use rho,
  so the gradient identity eq. (16), dH/dl_i = 2 M_i (l_i - centroid_i), holds for them.
* The mean over cell ∩ sensing disc (section 4.5, the phi-bar of eq. 26) averages the raw
  phi, negative values included: it is the measurement the spray law reacts to.
* A cell of zero mass keeps its robot's position as centroid; the mean of an empty set is 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from fodiff_core.coverage import cells
from fodiff_core.coverage.validation import as_nonnegative, as_positions, as_values
from fodiff_core.errors import ParameterError

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


def _frozen(array: FloatArray) -> FloatArray:
    array.flags.writeable = False
    return array


class _Grid(NamedTuple):
    """A grid of points, laid out for ``SensorLayout.distance2``.

    Attributes:
        lines: ``(2, L, 1)`` the grid's abscissae (row 0) and ordinates (row 1), each padded
            to the longer of the two with zeros (``L`` lines, the padding never read).
        column: ``(n,)`` each point's abscissa as an index into ``lines[0]``.
        row: ``(n,)`` each point's ordinate as an index into ``lines[1]``.
    """

    lines: FloatArray
    column: IntArray
    row: IntArray


def _grid(x: FloatArray, y: FloatArray) -> _Grid | None:
    """The points as a grid, if they are the row-major product of their distinct x and y."""
    columns, rows = np.unique(x), np.unique(y)
    if columns.size * rows.size != x.size:
        return None
    column = np.tile(np.arange(columns.size), rows.size)
    row = np.repeat(np.arange(rows.size), columns.size)
    if not (np.array_equal(x, columns[column]) and np.array_equal(y, rows[row])):
        return None
    lines = np.zeros((2, max(columns.size, rows.size), 1))
    lines[0, : columns.size, 0], lines[1, : rows.size, 0] = columns, rows
    return _Grid(lines=lines, column=column, row=row)


@dataclass(frozen=True, eq=False)
class CellStats:
    """What the coordinator reports per robot cell.

    Attributes:
        mass: ``(m,)`` eq. (12), sum of rho * area over the sensors of each cell.
        centroid: ``(m, 2)`` eq. (13) with weights rho * area; a massless cell keeps the
            robot's position.
        mean: ``(m,)`` mean phi over the sensors of cell ∩ disc of radius r_i (section 4.5);
            0 when no sensor lies in that set.
    """

    mass: FloatArray
    centroid: FloatArray
    mean: FloatArray

    def __post_init__(self) -> None:
        m = self.mass.shape[0]
        if self.centroid.shape != (m, 2) or self.mean.shape != (m,):
            raise ParameterError(
                f"CellStats shapes disagree: mass {self.mass.shape}, "
                f"centroid {self.centroid.shape}, mean {self.mean.shape}"
            )
        for array in (self.mass, self.centroid, self.mean):
            _frozen(array)


class Assignment(NamedTuple):
    """The nearest robot of every sensor (eq. 11) for one set of robot positions.

    A named tuple: the coordinator makes one whenever the robots move (every step).

    Attributes:
        robots: ``(m, 2)`` the robot positions.
        labels: ``(n,)`` index of each sensor's nearest robot, ties to the lowest index.
        distance2: ``(n,)`` squared distance of each sensor to that robot.
    """

    robots: FloatArray
    labels: IntArray
    distance2: FloatArray


class SensorLayout:
    """Sensor points in the unit square with their areas, validated and laid out once.

    The coordinator builds one layout per run and calls ``assign`` and ``stats`` every step
    (``cell_stats`` does both); the module-level functions build a throw-away layout per
    call.

    Args:
        points: ``(n, 2)`` sensor positions in [0, 1]^2 (e.g. ``Grid.sensor_positions()``).
        area: Area each sensor stands for: a scalar (uniform grid) or ``(n,)`` weights >= 0.
    """

    __slots__ = ("_area", "_grid", "_points", "_x", "_y")

    def __init__(self, points: npt.ArrayLike, area: npt.ArrayLike) -> None:
        positions = as_positions("points", points, in_square=True)
        self._points = _frozen(positions.copy())
        self._x = _frozen(np.ascontiguousarray(positions[:, 0]))
        self._y = _frozen(np.ascontiguousarray(positions[:, 1]))
        self._area = _frozen(as_nonnegative("area", area, positions.shape[0]).copy())
        self._grid = _grid(self._x, self._y)

    @property
    def points(self) -> FloatArray:
        """``(n, 2)`` sensor positions (read-only)."""
        return self._points

    @property
    def x(self) -> FloatArray:
        """``(n,)`` contiguous abscissae of the sensors (read-only)."""
        return self._x

    @property
    def y(self) -> FloatArray:
        """``(n,)`` contiguous ordinates of the sensors (read-only)."""
        return self._y

    @property
    def area(self) -> FloatArray:
        """``(n,)`` area of each sensor (read-only)."""
        return self._area

    def distance2(self, robots: FloatArray) -> FloatArray:
        """``(n, m)`` squared distance ``dx * dx + dy * dy`` of each sensor to each robot.

        All robots at once, a sensor's distances contiguous (``argmin`` along a strided axis
        is several times slower). On a grid of sensors (the field's) the squares are taken
        once per grid line and gathered per sensor (two ``take``s of rows of ``m``
        contiguous floats, the second added in place): the same floats in a few calls, where
        a broadcast sum would run an inner loop only ``m`` long for every sensor.
        """
        if self._grid is None:
            dx = self._x[:, np.newaxis] - robots[:, 0]
            dy = self._y[:, np.newaxis] - robots[:, 1]
            return dx * dx + dy * dy
        grid = self._grid
        offsets = grid.lines - robots.T[:, np.newaxis, :]  # (2, L, m): dx per column, dy per row
        offsets *= offsets
        squares: FloatArray = offsets[0].take(grid.column, axis=0)  # (n, m): each dx^2,
        squares += offsets[1].take(grid.row, axis=0)  # plus its dy^2
        return squares

    def partition(self, robots: npt.ArrayLike) -> IntArray:
        """Index of the nearest robot per sensor (eq. 11), ties to the lowest index."""
        return self.assign(robots).labels

    def weights(self, density: npt.ArrayLike) -> FloatArray:
        """CVT weights ``max(phi, 0) * area`` per sensor (``density`` in points order)."""
        return cells.weights(as_values("density", density, self._x.shape[0]), self._area)

    def assign(self, robots: npt.ArrayLike) -> Assignment:
        """Each sensor's nearest robot (eq. 11): what ``stats`` needs besides the density."""
        return self.assign_valid(as_positions("robots", robots))

    def assign_valid(self, robots: FloatArray) -> Assignment:
        """``assign`` of robots already valid: a finite ``(m, 2)`` float64 array, m >= 1.

        For a caller that validated the positions at its boundary (the coordinator's
        messages, the robots' own dynamics) and assigns every step; nothing is checked.
        """
        labels, distance2 = cells.nearest(self.distance2(robots))
        return Assignment(robots=robots, labels=labels, distance2=distance2)

    def stats(
        self, density: npt.ArrayLike, assignment: Assignment, sensing_radius: npt.ArrayLike
    ) -> CellStats:
        """Mass, centroid and disc mean of each cell of ``assignment`` (from ``assign``).

        Args:
            density: Concentration phi at the sensors, ``n`` values in points order
                (any shape, read row-major).
            assignment: The sensors' nearest robots.
            sensing_radius: r_i of section 4.5, a scalar or ``(m,)``, each >= 0.
        """
        phi = as_values("density", density, self._x.shape[0])
        positions = assignment.robots
        radius = as_nonnegative("sensing_radius", sensing_radius, positions.shape[0])
        labels = assignment.labels
        weights = cells.weights(phi, self._area)
        mass, centroid = cells.mass_and_centroid(weights, self._x, self._y, labels, positions)
        inside = assignment.distance2 < (radius * radius)[labels]
        mean = cells.disc_means(phi, cells.discs(labels, inside, positions.shape[0]))
        return CellStats(mass=mass, centroid=centroid, mean=np.array(mean))

    def cell_stats(
        self, density: npt.ArrayLike, robots: npt.ArrayLike, sensing_radius: npt.ArrayLike
    ) -> CellStats:
        """Mass, centroid and disc mean of each robot's cell: ``stats`` of ``assign(robots)``."""
        return self.stats(density, self.assign(robots), sensing_radius)

    def coverage_cost(self, density: npt.ArrayLike, robots: npt.ArrayLike) -> float:
        """H of eq. (15): sum over cells of rho * |p - l_i|^2 * area."""
        return cells.cost(self.weights(density), self.assign(robots).distance2)


def partition(points: npt.ArrayLike, robots: npt.ArrayLike) -> IntArray:
    """Index of the nearest robot per point (eq. 11), ties to the lowest index."""
    return SensorLayout(points, 0.0).partition(robots)


def cell_stats(
    points: npt.ArrayLike,
    density: npt.ArrayLike,
    area: npt.ArrayLike,
    robots: npt.ArrayLike,
    sensing_radius: npt.ArrayLike,
) -> CellStats:
    """Mass (eq. 12), centroid (eq. 13) and disc mean (section 4.5) of each robot's cell.

    See ``SensorLayout.cell_stats``; build a ``SensorLayout`` once to call it every step.
    """
    return SensorLayout(points, area).cell_stats(density, robots, sensing_radius)


def coverage_cost(
    points: npt.ArrayLike, density: npt.ArrayLike, area: npt.ArrayLike, robots: npt.ArrayLike
) -> float:
    """H of eq. (15): sum over cells of max(density, 0) * |p - l_i|^2 * area."""
    return SensorLayout(points, area).coverage_cost(density, robots)
