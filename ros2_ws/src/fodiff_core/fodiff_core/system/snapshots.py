"""Plain snapshots the step objects exchange: exactly what the fodiff_msgs messages carry.

Only ints, Python floats (float64) and read-only float64 arrays, so a ROS node can turn a
message into a snapshot and back without changing a bit.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError

FloatArray = npt.NDArray[np.float64]
Point = tuple[float, float]


def frozen_array(values: npt.ArrayLike, shape: tuple[int, ...] | None = None) -> FloatArray:
    """Return ``values`` as a read-only float64 copy, checked against ``shape`` if given."""
    array = np.array(values, dtype=np.float64)
    if shape is not None and array.shape != shape:
        raise ParameterError(f"array has shape {array.shape}; expected {shape}")
    array.flags.writeable = False
    return array


def point(values: npt.ArrayLike) -> Point:
    """Return a 2-vector as a pair of Python floats (bit-exact float64)."""
    x, y = np.asarray(values, dtype=np.float64).tolist()
    return (float(x), float(y))


@dataclass(frozen=True, eq=False)
class FieldSnapshot:
    """The field at ``t_k`` (FieldState).

    Attributes:
        step: k.
        t: ``k * dt``.
        nx: Subdivisions along x; the sensor rows hold ``nx - 1`` values.
        ny: Subdivisions along y.
        sensors: phi at the ``(ny-1)*(nx-1)`` interior nodes, flat row-major, read-only.
        amount: Integral of phi over the square.
        l2_norm_nodal: Euclidean norm of the nodal amounts (the paper's "state L2 norm").
        l2_norm: ``sqrt(int phi^2)``.
        peak: ``max phi``.
        wasted: Cumulative neutraliser clipped away (amount).
    """

    step: int
    t: float
    nx: int
    ny: int
    sensors: FloatArray
    amount: float
    l2_norm_nodal: float
    l2_norm: float
    peak: float
    wasted: float


class CellPolygons:
    """The cell polygons of one step, made by one call when first read.

    The coordinator partitions the sensors every step, but only messages, markers and bags
    read the polygons; the headless driver and the actuators never do.
    """

    __slots__ = ("_make", "_polygons")

    def __init__(self, make: Callable[[], Sequence[npt.ArrayLike]]) -> None:
        """Hold ``make``, which returns every cell's ``(K, 2)`` polygon, in cell order."""
        self._make: Callable[[], Sequence[npt.ArrayLike]] | None = make
        self._polygons: tuple[FloatArray, ...] = ()

    @classmethod
    def of(cls, polygons: Sequence[npt.ArrayLike]) -> CellPolygons:
        """Polygons known already (e.g. decoded from a message)."""
        made = cls(lambda: polygons)
        made._read()
        return made

    def _read(self) -> tuple[FloatArray, ...]:
        if self._make is not None:
            self._polygons = tuple(frozen_array(polygon) for polygon in self._make())
            self._make = None
        return self._polygons

    @property
    def made(self) -> bool:
        """Whether the polygons have been made (read, or given)."""
        return self._make is None

    def __getitem__(self, index: int) -> FloatArray:
        """The polygon of cell ``index`` (read-only), making them all on the first read."""
        return self._read()[index]

    def __eq__(self, other: object) -> bool:
        """Equal polygons, vertex for vertex (as a snapshot and its message's conversion)."""
        if not isinstance(other, CellPolygons):
            return NotImplemented
        mine, theirs = self._read(), other._read()
        return len(mine) == len(theirs) and all(
            np.array_equal(a, b) for a, b in zip(mine, theirs, strict=True)
        )

    __hash__ = None  # type: ignore[assignment]  # equal by value, not hashable


class CellReport(NamedTuple):
    """One robot's cell at ``t_k`` (RobotCell).

    A named tuple: the coordinator makes one per robot every step, at half the cost of a
    frozen dataclass.

    Attributes:
        robot_id: The robot.
        centroid: Desired position (eq. 13), refreshed on coverage steps only.
        mass: Cell mass (eq. 12), amount.
        mean: Mean concentration over cell ∩ sensing disc (section 4.5), in the
            controllers' unit (nodal ``h^2 phi`` or density ``phi``).
        polygons: The polygons of the step's cells, made when first read.
        entry: This cell's place in ``polygons``.
    """

    robot_id: int
    centroid: Point
    mass: float
    mean: float
    polygons: CellPolygons
    entry: int = 0

    @property
    def polygon(self) -> FloatArray:
        """``(K, 2)`` counter-clockwise cell clipped to the square, read-only.

        ``(0, 2)`` for an empty cell, and in an actuator's own-cell snapshot, which leaves
        it out.
        """
        return self.polygons[self.entry]


@dataclass(frozen=True, eq=False)
class CoverageSnapshot:
    """The coordinator's partition at ``t_k`` (CoverageState).

    Attributes:
        step: k.
        t: ``k * dt``.
        refreshed: True on coverage steps (centroids recomputed at ``t_k``).
        unit: Unit of ``CellReport.mean``: ``"nodal"`` or ``"density"``.
        cells: One report per live robot, in increasing ``robot_id``.
    """

    step: int
    t: float
    refreshed: bool
    unit: str
    cells: tuple[CellReport, ...]

    @cached_property
    def _by_id(self) -> dict[int, CellReport]:
        # every actuator node looks its cell up: a dict, not a scan of m cells (m lookups a
        # step), made on the first lookup (the headless driver reads ``cells`` in order)
        return {report.robot_id: report for report in self.cells}

    def cell(self, robot_id: int) -> CellReport:
        """Return the report of ``robot_id``.

        Raises:
            KeyError: the robot is not in this snapshot (lost, or unknown).
        """
        try:
            return self._by_id[robot_id]
        except KeyError:
            raise KeyError(
                f"robot {robot_id} is not in the coverage snapshot of step {self.step}"
            ) from None


@dataclass(frozen=True)
class ActuatorSnapshot:
    """A robot's state at ``t_k`` (ActuatorState).

    Attributes:
        step: k.
        robot_id: The robot.
        position: ``l_i(t_k)``.
        velocity: ``dl_i/dt (t_k)``.
        sprayed: Neutraliser sprayed so far (amount).
    """

    step: int
    robot_id: int
    position: Point
    velocity: Point
    sprayed: float


@dataclass(frozen=True)
class SprayCommandData:
    """A robot's spray over ``[t_k, t_{k+1}]`` (SprayCommand).

    Attributes:
        step: k.
        robot_id: The robot.
        position: Where it sprays, ``l_i(t_k)``.
        rate: ``u_s`` of eq. (26), amount per second, <= 0.
    """

    step: int
    robot_id: int
    position: Point
    rate: float
