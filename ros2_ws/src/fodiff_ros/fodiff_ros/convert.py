"""Messages <-> core snapshots, bit for bit, with validation of everything that comes in.

Outgoing conversions build rosbags' message objects (``fodiff_ros.wire`` encodes them) and
copy float64 values unchanged; incoming ones read any message object with the fields of
the type (rosbags' as decoded from the wire, or rclpy's) and reject (MessageError) one whose
sizes, ids or values cannot come from a sound peer, so a node can count it and go on. Stamps
are simulated time ``t_k = k dt``, computed in integer nanoseconds.
"""

from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Time
from fodiff_core.system import (
    ActuatorSnapshot,
    CellPolygons,
    CellReport,
    CoverageSnapshot,
    FieldSnapshot,
    SprayCommandData,
)
from fodiff_core.system.snapshots import FloatArray, frozen_array
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

from fodiff_ros.errors import MessageError
from fodiff_ros.wire import Message, rosbags_class

FRAME_ID = "map"
UNITS = ("nodal", "density")
# The polygon of a cell converted without it (an actuator's own cell).
_NO_POLYGON = CellPolygons.of([np.empty((0, 2))])

# rosbags' classes of the messages the nodes send (``fodiff_ros.wire`` encodes them)
_TIME = rosbags_class("builtin_interfaces/msg/Time")
_HEADER = rosbags_class("std_msgs/msg/Header")
_POINT = rosbags_class("geometry_msgs/msg/Point")
_VECTOR3 = rosbags_class("geometry_msgs/msg/Vector3")
_FIELD_STATE = rosbags_class("fodiff_msgs/msg/FieldState")
_ACTUATOR_STATE = rosbags_class("fodiff_msgs/msg/ActuatorState")
_SPRAY_COMMAND = rosbags_class("fodiff_msgs/msg/SprayCommand")
_COVERAGE_STATE = rosbags_class("fodiff_msgs/msg/CoverageState")
_ROBOT_CELL = rosbags_class("fodiff_msgs/msg/RobotCell")


def _sec_nanosec(step: int, dt_ns: int) -> tuple[int, int]:
    """Step ``step``'s simulated time ``step * dt`` as (seconds, nanoseconds), exactly."""
    sec, nanosec = divmod(step * dt_ns, 1_000_000_000)
    return sec, nanosec


def set_time(time: Time, step: int, dt_ns: int) -> None:
    """Set the rosidl ``time`` (of /clock or a visualisation message) to step ``step``'s time."""
    time.sec, time.nanosec = _sec_nanosec(step, dt_ns)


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


def _header(step: int, dt_ns: int) -> Message:
    """The Header of step ``step``'s messages: its simulated time, frame map."""
    sec, nanosec = _sec_nanosec(step, dt_ns)
    return _HEADER(stamp=_TIME(sec=sec, nanosec=nanosec), frame_id=FRAME_ID)


def _point(x: float, y: float) -> Message:
    return _POINT(x=x, y=y, z=0.0)


# --- FieldState ---------------------------------------------------------------------------


def field_state_msg(snapshot: FieldSnapshot, dt_ns: int) -> Message:
    """FieldState of a field snapshot."""
    return _FIELD_STATE(
        header=_header(snapshot.step, dt_ns),
        step=snapshot.step,
        nx=snapshot.nx,
        ny=snapshot.ny,
        x_min=0.0,
        x_max=1.0,
        y_min=0.0,
        y_max=1.0,
        concentration=np.ascontiguousarray(snapshot.sensors, dtype=np.float64),
        amount=snapshot.amount,
        l2_norm_nodal=snapshot.l2_norm_nodal,
        l2_norm=snapshot.l2_norm,
        peak=snapshot.peak,
        wasted=snapshot.wasted,
    )


def field_snapshot(message: Message, nx: int, ny: int, dt: float) -> FieldSnapshot:
    """Field snapshot of a FieldState from a grid of ``nx`` x ``ny`` subdivisions.

    Raises:
        MessageError: another grid, a wrong number of values, or a non-finite value (in
            the concentrations or the metrics).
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
        amount=_finite(message.amount, "amount"),
        l2_norm_nodal=_finite(message.l2_norm_nodal, "l2_norm_nodal"),
        l2_norm=_finite(message.l2_norm, "l2_norm"),
        peak=_finite(message.peak, "peak"),
        wasted=_finite(message.wasted, "wasted"),
    )


# --- ActuatorState ------------------------------------------------------------------------


def actuator_state_msg(snapshot: ActuatorSnapshot, dt_ns: int) -> Message:
    """ActuatorState of an actuator snapshot."""
    return _ACTUATOR_STATE(
        header=_header(snapshot.step, dt_ns),
        step=snapshot.step,
        robot_id=snapshot.robot_id,
        position=_point(*snapshot.position),
        velocity=_VECTOR3(x=snapshot.velocity[0], y=snapshot.velocity[1], z=0.0),
        sprayed=snapshot.sprayed,
    )


def actuator_snapshot(message: Message, robot_id: int) -> ActuatorSnapshot:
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


def spray_command_msg(data: SprayCommandData, dt_ns: int) -> Message:
    """SprayCommand of a spray command."""
    return _SPRAY_COMMAND(
        header=_header(data.step, dt_ns),
        step=data.step,
        robot_id=data.robot_id,
        position=_point(*data.position),
        rate=data.rate,
    )


def spray_command_data(message: Message, robot_id: int) -> SprayCommandData:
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


def coverage_state_msg(snapshot: CoverageSnapshot, dt_ns: int) -> Message:
    """CoverageState of a coverage snapshot."""
    return _COVERAGE_STATE(
        header=_header(snapshot.step, dt_ns),
        step=snapshot.step,
        centroids_refreshed=snapshot.refreshed,
        unit=snapshot.unit,
        cells=[
            _ROBOT_CELL(
                robot_id=report.robot_id,
                centroid=_point(*report.centroid),
                mass=report.mass,
                mean_concentration=report.mean,
                polygon=np.ascontiguousarray(report.polygon, dtype=np.float64).ravel(),
            )
            for report in snapshot.cells
        ],
    )


def _checked_cells(message: Message) -> list[Message]:
    """The cells of a CoverageState whose unit and robot ids are sound."""
    if message.unit not in UNITS:
        raise MessageError(f"CoverageState unit {message.unit!r} is not one of {UNITS}")
    ids = [cell.robot_id for cell in message.cells]
    if ids != sorted(set(ids)):
        raise MessageError(f"CoverageState robot ids {ids} are not increasing and unique")
    cells: list[Message] = message.cells
    return cells


def _polygon(cell: Message) -> FloatArray:
    coordinates = np.frombuffer(cell.polygon, dtype=np.float64)
    if coordinates.size % 2 or not np.isfinite(coordinates).all():
        raise MessageError(
            f"polygon of robot {cell.robot_id} is not finite (x, y) pairs: "
            f"{coordinates.size} values"
        )
    return coordinates.reshape(-1, 2)


def _cell_report(cell: Message, polygons: CellPolygons, entry: int) -> CellReport:
    return CellReport(
        robot_id=cell.robot_id,
        centroid=_in_square(cell.centroid.x, cell.centroid.y, "centroid"),
        mass=_finite(cell.mass, "mass"),
        mean=_finite(cell.mean_concentration, "mean_concentration"),
        polygons=polygons,
        entry=entry,
    )


def coverage_snapshot(message: Message, dt: float, robot_id: int | None = None) -> CoverageSnapshot:
    """Coverage snapshot of a CoverageState; with ``robot_id``, of that robot's cell only.

    An actuator uses its own cell's centroid, mass and mean only, so only those are
    converted (and checked); its snapshot holds no cell if the robot is not in the message,
    and the cell's polygon is left out (empty). Between processes every numpy call is dear
    (cold caches, ``docs/design-notes.md``), and the actuator never reads the polygon.

    Raises:
        MessageError: an unknown unit, repeated or unsorted robot ids, centroids outside the
            square, non-finite values.
    """
    cells = _checked_cells(message)
    if robot_id is None:
        polygons = CellPolygons.of([_polygon(cell) for cell in cells])
        reports = tuple(_cell_report(cell, polygons, n) for n, cell in enumerate(cells))
    else:
        own = [cell for cell in cells if cell.robot_id == robot_id]
        reports = tuple(_cell_report(cell, _NO_POLYGON, 0) for cell in own)
    return CoverageSnapshot(
        step=message.step,
        t=message.step * dt,
        refreshed=message.centroids_refreshed,
        unit=message.unit,
        cells=reports,
    )
