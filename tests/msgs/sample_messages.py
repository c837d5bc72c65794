"""One filled-in instance of every fodiff message, shared by the tests and the peer process."""

from __future__ import annotations

from typing import Any

from fodiff_msgs.msg import ActuatorState, CoverageState, FieldState, RobotCell, SprayCommand
from geometry_msgs.msg import Point, Vector3


def _stamp(message: Any, seconds: int, nanoseconds: int, step: int) -> Any:
    message.header.stamp.sec = seconds
    message.header.stamp.nanosec = nanoseconds
    message.header.frame_id = "map"
    message.step = step
    return message


def field_state() -> FieldState:
    message = _stamp(FieldState(), 1, 4_000_000, 251)
    message.nx, message.ny = 30, 30
    message.x_min, message.x_max, message.y_min, message.y_max = 0.0, 1.0, 0.0, 1.0
    message.concentration = [0.1 * i - 3.0 for i in range(29 * 29)]
    message.amount, message.l2_norm_nodal, message.l2_norm = 8.25, 0.84, 3.5
    message.peak, message.wasted = 120.5, 1e-300
    return message


def actuator_state() -> ActuatorState:
    message = _stamp(ActuatorState(), 2, 0, 500)
    message.robot_id = 3
    message.position = Point(x=0.66, y=0.33, z=0.0)
    message.velocity = Vector3(x=-0.125, y=2.5e-7, z=0.0)
    message.sprayed = 4.75
    return message


def spray_command() -> SprayCommand:
    message = _stamp(SprayCommand(), 5, 996_000_000, 1499)
    message.robot_id = 1
    message.position = Point(x=0.8, y=0.2, z=0.0)
    message.rate = -13.0625
    return message


def coverage_state() -> CoverageState:
    message = _stamp(CoverageState(), 1, 200_000_000, 300)
    message.centroids_refreshed = True
    message.unit = "nodal"
    cells = []
    for robot in range(4):
        cell = RobotCell()
        cell.robot_id = robot
        cell.centroid = Point(x=0.25 + 0.5 * (robot % 2), y=0.25 + 0.5 * (robot // 2), z=0.0)
        cell.mass = 1.5 * robot
        cell.mean_concentration = 0.001 * robot
        cell.polygon = [0.0, 0.0, 0.5, 0.0, 0.5, 0.5]
        cells.append(cell)
    message.cells = cells
    return message


SAMPLES = {
    "FieldState": field_state,
    "ActuatorState": actuator_state,
    "SprayCommand": spray_command,
    "CoverageState": coverage_state,
}
