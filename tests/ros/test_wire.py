"""The lockstep messages on the wire: rosbags' CDR and rclpy's are the same bytes' worth."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.scenario import Scenario
from fodiff_core.system import (
    ActuatorSnapshot,
    CoordinatorStep,
    FieldStep,
    SprayCommandData,
)
from fodiff_msgs.msg import ActuatorState, CoverageState, FieldState, SprayCommand
from fodiff_ros.convert import (
    actuator_snapshot,
    actuator_state_msg,
    coverage_snapshot,
    coverage_state_msg,
    field_snapshot,
    field_state_msg,
    spray_command_data,
    spray_command_msg,
    step_nanoseconds,
)
from fodiff_ros.errors import MessageError
from fodiff_ros.wire import decode, encode, type_name
from rclpy.serialization import deserialize_message, serialize_message

pytestmark = pytest.mark.ros

DT = 0.004
DT_NS = step_nanoseconds(DT)


def _snapshots() -> list[tuple[type, object, object, object]]:
    """(rosidl class, snapshot, message, snapshot of the message) for each lockstep type."""
    scenario = Scenario()
    field = FieldStep(scenario)
    field.advance([])
    state = field.state()
    positions = dict(enumerate(scenario.robots.positions()))
    coverage = CoordinatorStep(scenario).update(0, np.linspace(0.0, 2.0, 841), positions)
    actuator = ActuatorSnapshot(
        step=3, robot_id=2, position=(0.25, 0.75), velocity=(-0.5, 1e-3), sprayed=0.125
    )
    spray = SprayCommandData(step=3, robot_id=2, position=(0.25, 0.75), rate=-1.5)
    return [
        (FieldState, state, field_state_msg(state, DT_NS), lambda m: field_snapshot(m, 30, 30, DT)),
        (CoverageState, coverage, coverage_state_msg(coverage, DT_NS),
         lambda m: coverage_snapshot(m, DT)),
        (ActuatorState, actuator, actuator_state_msg(actuator, DT_NS),
         lambda m: actuator_snapshot(m, 2)),
        (SprayCommand, spray, spray_command_msg(spray, DT_NS), lambda m: spray_command_data(m, 2)),
    ]


def _same(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if hasattr(a, "__dataclass_fields__"):
        return type(a) is type(b) and all(
            _same(getattr(a, name), getattr(b, name)) for name in a.__dataclass_fields__
        )
    return a == b


@pytest.mark.parametrize("index", range(4), ids=["field", "coverage", "actuator", "spray"])
def test_our_bytes_read_back_bit_for_bit_by_rclpy_and_by_us(index: int) -> None:
    rosidl_class, snapshot, message, back = _snapshots()[index]
    data = encode(message)
    assert _same(back(deserialize_message(data, rosidl_class)), snapshot)  # rclpy reads ours
    assert _same(back(decode(data, type_name(rosidl_class))), snapshot)
    rclpy_bytes = serialize_message(deserialize_message(data, rosidl_class))
    assert _same(back(decode(rclpy_bytes, type_name(rosidl_class))), snapshot)  # we read rclpy's


def test_the_stamp_is_the_step_time_in_integer_nanoseconds() -> None:
    spray = SprayCommandData(step=1501, robot_id=0, position=(0.5, 0.5), rate=0.0)
    message = deserialize_message(encode(spray_command_msg(spray, DT_NS)), SprayCommand)
    assert (message.header.stamp.sec, message.header.stamp.nanosec) == (6, 4_000_000)
    assert message.header.frame_id == "map"


def test_bytes_that_are_no_message_are_a_message_error() -> None:
    name = type_name(FieldState)
    full = serialize_message(FieldState(nx=30, ny=30, concentration=[1.0] * 841))
    for data in (b"", b"\x00\x01\x00\x00\xff", full[: len(full) // 2]):
        with pytest.raises(MessageError, match="are not a fodiff_msgs/msg/FieldState"):
            decode(data, name)
