"""Every incoming message type, fuzzed: the converters accept only messages whose every
number is sound and reject the rest with a MessageError, so no step object sees a NaN."""

from __future__ import annotations

import contextlib
import math
from typing import Any

import numpy as np
import pytest
from fodiff_ros.convert import (
    actuator_snapshot,
    coverage_snapshot,
    field_snapshot,
    spray_command_data,
)
from fodiff_ros.errors import MessageError
from fodiff_ros.events import run_event_data
from fodiff_ros.wire import decode, rosbags_class
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytestmark = pytest.mark.ros

NX = NY = 30
DT = 0.004
FUZZ = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])

numbers = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [0.0, 0.5, 1.0, -1.0, math.nan, math.inf]
)
ids = st.integers(min_value=0, max_value=2**32 - 1) | st.integers(min_value=0, max_value=4)
steps = st.integers(min_value=0, max_value=2**64 - 1)

Point = rosbags_class("geometry_msgs/msg/Point")
Vector3 = rosbags_class("geometry_msgs/msg/Vector3")
Header = rosbags_class("std_msgs/msg/Header")
Time = rosbags_class("builtin_interfaces/msg/Time")
HEADER = Header(stamp=Time(sec=0, nanosec=0), frame_id="map")


def finite(*values: Any) -> bool:
    return all(np.isfinite(np.asarray(value, dtype=np.float64)).all() for value in values)


def accepted(convert: Any, message: Any, *args: Any) -> Any:
    try:
        return convert(message, *args)
    except MessageError:
        return None


@FUZZ
@given(
    nx=st.sampled_from([NX, 29, 0]),
    size=st.sampled_from([(NX - 1) * (NY - 1), 0, 3]),
    fill=numbers,
    metrics=st.lists(numbers, min_size=5, max_size=5),
)
def test_field_states(nx: int, size: int, fill: float, metrics: list[float]) -> None:
    message = rosbags_class("fodiff_msgs/msg/FieldState")(
        header=HEADER, step=1, nx=nx, ny=NY, x_min=0.0, x_max=1.0, y_min=0.0, y_max=1.0,
        concentration=np.full(size, fill), amount=metrics[0], l2_norm_nodal=metrics[1],
        l2_norm=metrics[2], peak=metrics[3], wasted=metrics[4],
    )
    snapshot = accepted(field_snapshot, message, NX, NY, DT)
    sound = nx == NX and size == (NX - 1) * (NY - 1) and finite(fill, metrics)
    assert (snapshot is not None) == sound
    if snapshot is not None:
        assert finite(snapshot.sensors, snapshot.amount, snapshot.peak, snapshot.wasted)


@FUZZ
@given(
    robot=ids,
    step=steps,
    position=st.tuples(numbers, numbers),
    rest=st.lists(numbers, min_size=3, max_size=3),
)
def test_actuator_states(
    robot: int, step: int, position: tuple[float, float], rest: list[float]
) -> None:
    message = rosbags_class("fodiff_msgs/msg/ActuatorState")(
        header=HEADER, step=step, robot_id=robot,
        position=Point(x=position[0], y=position[1], z=0.0),
        velocity=Vector3(x=rest[0], y=rest[1], z=0.0), sprayed=rest[2],
    )
    snapshot = accepted(actuator_snapshot, message, 2)
    sound = robot == 2 and all(0.0 <= p <= 1.0 for p in position) and finite(rest)
    assert (snapshot is not None) == sound
    if snapshot is not None:
        assert finite(snapshot.position, snapshot.velocity, snapshot.sprayed)


@FUZZ
@given(robot=ids, step=steps, position=st.tuples(numbers, numbers), rate=numbers)
def test_spray_commands(robot: int, step: int, position: tuple[float, float], rate: float) -> None:
    message = rosbags_class("fodiff_msgs/msg/SprayCommand")(
        header=HEADER, step=step, robot_id=robot,
        position=Point(x=position[0], y=position[1], z=0.0),
        rate=rate,
    )
    command = accepted(spray_command_data, message, 1)
    sound = robot == 1 and all(0.0 <= p <= 1.0 for p in position) and finite(rate) and rate <= 0
    assert (command is not None) == sound
    if command is not None:
        assert finite(command.position, command.rate)


cells = st.builds(
    lambda robot, centroid, mass, mean, polygon: rosbags_class("fodiff_msgs/msg/RobotCell")(
        robot_id=robot, centroid=Point(x=centroid[0], y=centroid[1], z=0.0), mass=mass,
        mean_concentration=mean, polygon=np.array(polygon, dtype=np.float64),
    ),
    ids, st.tuples(numbers, numbers), numbers, numbers, st.lists(numbers, max_size=7),
)


@FUZZ
@given(
    unit=st.sampled_from(["nodal", "density", "furlongs", ""]),
    robot_cells=st.lists(cells, max_size=5),
)
def test_coverage_states(unit: str, robot_cells: list[Any]) -> None:
    message = rosbags_class("fodiff_msgs/msg/CoverageState")(
        header=HEADER, step=3, centroids_refreshed=True, unit=unit, cells=robot_cells
    )
    for robot_id in (None, 2):  # the coordinator's view, and an actuator's
        snapshot = accepted(coverage_snapshot, message, DT, robot_id)
        if snapshot is None:
            continue
        for cell in snapshot.cells:
            assert finite(cell.centroid, cell.mass, cell.mean, cell.polygon)
            assert all(0.0 <= value <= 1.0 for value in cell.centroid)


@FUZZ
@given(kind=st.integers(min_value=0, max_value=255), robot=st.integers(-2**31, 2**31 - 1))
def test_run_events(kind: int, robot: int) -> None:
    message = rosbags_class("fodiff_msgs/msg/RunEvent")(
        header=HEADER, kind=kind, node="field", robot_id=robot, step=1, topic="", count=0,
        detail="",
    )
    event = accepted(run_event_data, message, 4)
    assert (event is not None) == (kind <= 2 and (-1 if kind == 2 else 0) <= robot <= 3)


@FUZZ
@given(data=st.binary(max_size=200), kind=st.sampled_from(
    ["FieldState", "ActuatorState", "SprayCommand", "CoverageState", "RunEvent"]
))
def test_arbitrary_bytes_decode_or_are_rejected(data: bytes, kind: str) -> None:
    with contextlib.suppress(MessageError):  # any other exception fails the test
        decode(data, f"fodiff_msgs/msg/{kind}")
