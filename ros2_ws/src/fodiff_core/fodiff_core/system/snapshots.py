"""Plain snapshots the step objects exchange: exactly what the fodiff_msgs messages carry.

Only ints, Python floats (float64) and read-only float64 arrays, so a ROS node can turn a
message into a snapshot and back without changing a bit.
"""

from __future__ import annotations

from dataclasses import dataclass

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


@dataclass(frozen=True, eq=False)
class CellReport:
    """One robot's cell at ``t_k`` (RobotCell).

    Attributes:
        robot_id: The robot.
        centroid: Desired position (eq. 13), refreshed on coverage steps only.
        mass: Cell mass (eq. 12), amount.
        mean: Mean concentration over cell ∩ sensing disc (section 4.5), in the
            controllers' unit (nodal ``h^2 phi`` or density ``phi``).
        polygon: ``(K, 2)`` counter-clockwise cell clipped to the square, read-only;
            ``(0, 2)`` for an empty cell, and in an actuator's own-cell snapshot, which
            leaves it out.
    """

    robot_id: int
    centroid: Point
    mass: float
    mean: float
    polygon: FloatArray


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

    def cell(self, robot_id: int) -> CellReport:
        """Return the report of ``robot_id``.

        Raises:
            KeyError: the robot is not in this snapshot (lost, or unknown).
        """
        for report in self.cells:
            if report.robot_id == robot_id:
                return report
        raise KeyError(f"robot {robot_id} is not in the coverage snapshot of step {self.step}")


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
