"""Messages <-> core snapshots, bit for bit, with validation of everything that comes in.

Outgoing conversions copy float64 values unchanged; incoming ones reject (MessageError) any
message whose sizes, ids or values cannot come from a sound peer, so a node can count it and
go on. Stamps are simulated time ``t_k = k dt``, computed in integer nanoseconds.
"""

from __future__ import annotations

import array
import math

import numpy as np
from builtin_interfaces.msg import Time
from fodiff_core.system import (
    ActuatorSnapshot,
    CellReport,
    CoverageSnapshot,
    FieldSnapshot,
    SprayCommandData,
)
from fodiff_core.system.snapshots import frozen_array
from fodiff_msgs.msg import ActuatorState, CoverageState, FieldState, RobotCell, SprayCommand
from fodiff_ros.errors import MessageError
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

FRAME_ID = "map"
UNITS = ("nodal", "density")


def set_time(time: Time, step: int, dt_ns: int) -> None:
    """Set ``time`` to step ``step``'s simulated time ``step * dt``, in integer nanoseconds.

    Fills the Time every message is built with rather than building a new one: messages
    are built every step, and each rosidl object costs microseconds.
    """
    time.sec, time.nanosec = divmod(step * dt_ns, 1_000_000_000)


def stamp(header: Header, step: int, dt_ns: int) -> None:
    """Stamp ``header`` with step ``step``'s simulated time, frame map."""
    set_time(header.stamp, step, dt_ns)
    header.frame_id = FRAME_ID


def clock_msg(step: int, dt_ns: int) -> Clock:
    """The /clock message of step ``step``."""
    message = Clock()
    set_time(message.clock, step, dt_ns)
    return message


def step_nanoseconds(dt: float) -> int:
    """``dt`` in whole nanoseconds (the stamps' resolution)."""
    return round(dt * 1e9)


def _finite(value: float, what: str) -> float:
    if not math.isfinite(value):
        raise MessageError(f"{what} = {value!r} is not finite")
    return float(value)


def _in_square(x: float, y: float, what: str) -> tuple[float, float]:
    if 0.0 <= x <= 1.0 and 0.0 <= y <= 1.0:  # false for NaN too
        return (float(x), float(y))
    _finite(x, f"{what}.x")
    _finite(y, f"{what}.y")
    raise MessageError(f"{what} = ({x!r}, {y!r}) is outside the unit square")


def _doubles(values: np.ndarray) -> array.array[float]:
    result = array.array("d")
    result.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return result


# --- FieldState ---------------------------------------------------------------------------


def field_state_msg(snapshot: FieldSnapshot, dt_ns: int) -> FieldState:
    """FieldState of a field snapshot."""
    message = FieldState()
    stamp(message.header, snapshot.step, dt_ns)
    message.step = snapshot.step
    message.nx, message.ny = snapshot.nx, snapshot.ny
    message.x_min, message.x_max, message.y_min, message.y_max = 0.0, 1.0, 0.0, 1.0
    message.concentration = _doubles(snapshot.sensors)
    message.amount = snapshot.amount
    message.l2_norm_nodal = snapshot.l2_norm_nodal
    message.l2_norm = snapshot.l2_norm
    message.peak = snapshot.peak
    message.wasted = snapshot.wasted
    return message


def field_snapshot(message: FieldState, nx: int, ny: int, dt: float) -> FieldSnapshot:
    """Field snapshot of a FieldState from a grid of ``nx`` x ``ny`` subdivisions.

    Raises:
        MessageError: another grid, a wrong number of values, or a non-finite value.
    """
    if (message.nx, message.ny) != (nx, ny):
        raise MessageError(f"FieldState grid {message.nx}x{message.ny}; expected {nx}x{ny}")
    sensors = np.frombuffer(message.concentration, dtype=np.float64)
    if sensors.size != (nx - 1) * (ny - 1):
        raise MessageError(
            f"FieldState has {sensors.size} concentrations; expected {(nx - 1) * (ny - 1)}"
        )
    if not np.isfinite(sensors).all():
        raise MessageError("FieldState concentration holds non-finite values")
    return FieldSnapshot(
        step=message.step,
        t=message.step * dt,
        nx=nx,
        ny=ny,
        sensors=frozen_array(sensors),
        amount=message.amount,
        l2_norm_nodal=message.l2_norm_nodal,
        l2_norm=message.l2_norm,
        peak=message.peak,
        wasted=message.wasted,
    )


# --- ActuatorState ------------------------------------------------------------------------


def actuator_state_msg(snapshot: ActuatorSnapshot, dt_ns: int) -> ActuatorState:
    """ActuatorState of an actuator snapshot."""
    message = ActuatorState()
    stamp(message.header, snapshot.step, dt_ns)
    message.step = snapshot.step
    message.robot_id = snapshot.robot_id
    message.position.x, message.position.y = snapshot.position
    message.velocity.x, message.velocity.y = snapshot.velocity
    message.sprayed = snapshot.sprayed
    return message


def actuator_snapshot(message: ActuatorState, robot_id: int) -> ActuatorSnapshot:
    """Actuator snapshot of an ActuatorState received on robot ``robot_id``'s topic.

    Raises:
        MessageError: another robot's id, a position outside the square, non-finite values.
    """
    if message.robot_id != robot_id:
        raise MessageError(f"ActuatorState of robot {message.robot_id} on robot {robot_id}'s topic")
    return ActuatorSnapshot(
        step=message.step,
        robot_id=robot_id,
        position=_in_square(message.position.x, message.position.y, "position"),
        velocity=(
            _finite(message.velocity.x, "velocity.x"),
            _finite(message.velocity.y, "velocity.y"),
        ),
        sprayed=_finite(message.sprayed, "sprayed"),
    )


# --- SprayCommand -------------------------------------------------------------------------


def spray_command_msg(data: SprayCommandData, dt_ns: int) -> SprayCommand:
    """SprayCommand of a spray command."""
    message = SprayCommand()
    stamp(message.header, data.step, dt_ns)
    message.step = data.step
    message.robot_id = data.robot_id
    message.position.x, message.position.y = data.position
    message.rate = data.rate
    return message


def spray_command_data(message: SprayCommand, robot_id: int) -> SprayCommandData:
    """Spray command of a SprayCommand received on robot ``robot_id``'s topic.

    Raises:
        MessageError: another robot's id, a position outside the square, a positive or
            non-finite rate (spray only neutralises).
    """
    if message.robot_id != robot_id:
        raise MessageError(f"SprayCommand of robot {message.robot_id} on robot {robot_id}'s topic")
    rate = _finite(message.rate, "rate")
    if rate > 0.0:
        raise MessageError(f"rate = {rate!r} is positive; a spray only neutralises (rate <= 0)")
    return SprayCommandData(
        step=message.step,
        robot_id=robot_id,
        position=_in_square(message.position.x, message.position.y, "position"),
        rate=rate,
    )


# --- CoverageState ------------------------------------------------------------------------


def coverage_state_msg(snapshot: CoverageSnapshot, dt_ns: int) -> CoverageState:
    """CoverageState of a coverage snapshot."""
    message = CoverageState()
    stamp(message.header, snapshot.step, dt_ns)
    message.step = snapshot.step
    message.centroids_refreshed = snapshot.refreshed
    message.unit = snapshot.unit
    cells = []
    for report in snapshot.cells:
        cell = RobotCell()
        cell.robot_id = report.robot_id
        cell.centroid.x, cell.centroid.y = report.centroid
        cell.mass = report.mass
        cell.mean_concentration = report.mean
        cell.polygon = _doubles(report.polygon.ravel())
        cells.append(cell)
    message.cells = cells
    return message


def _checked_cells(message: CoverageState) -> list[RobotCell]:
    """The cells of a CoverageState whose unit and robot ids are sound."""
    if message.unit not in UNITS:
        raise MessageError(f"CoverageState unit {message.unit!r} is not one of {UNITS}")
    ids = [cell.robot_id for cell in message.cells]
    if ids != sorted(set(ids)):
        raise MessageError(f"CoverageState robot ids {ids} are not increasing and unique")
    cells: list[RobotCell] = message.cells
    return cells


def _cell_report(cell: RobotCell) -> CellReport:
    coordinates = np.frombuffer(cell.polygon, dtype=np.float64)
    if coordinates.size % 2 or not np.isfinite(coordinates).all():
        raise MessageError(
            f"polygon of robot {cell.robot_id} is not finite (x, y) pairs: "
            f"{coordinates.size} values"
        )
    polygon = coordinates.reshape(-1, 2).copy()
    polygon.flags.writeable = False
    return CellReport(
        robot_id=cell.robot_id,
        centroid=_in_square(cell.centroid.x, cell.centroid.y, "centroid"),
        mass=_finite(cell.mass, "mass"),
        mean=_finite(cell.mean_concentration, "mean_concentration"),
        polygon=polygon,
    )


def coverage_snapshot(
    message: CoverageState, dt: float, robot_id: int | None = None
) -> CoverageSnapshot:
    """Coverage snapshot of a CoverageState; with ``robot_id``, of that robot's cell only.

    An actuator uses its own cell only, so only that cell's values are converted (and
    checked); its snapshot holds no cell if the robot is not in the message.

    Raises:
        MessageError: an unknown unit, repeated or unsorted robot ids, centroids outside the
            square, non-finite values.
    """
    cells = _checked_cells(message)
    if robot_id is not None:
        cells = [cell for cell in cells if cell.robot_id == robot_id]
    return CoverageSnapshot(
        step=message.step,
        t=message.step * dt,
        refreshed=message.centroids_refreshed,
        unit=message.unit,
        cells=tuple(_cell_report(cell) for cell in cells),
    )
