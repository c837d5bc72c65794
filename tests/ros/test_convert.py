"""Message conversions: stamps in place, an actuator's own cell, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fodiff_core.scenario import Scenario
from fodiff_core.system import CoordinatorStep, CoverageSnapshot
from fodiff_msgs.msg import CoverageState, FieldState
from fodiff_ros.convert import (
    coverage_snapshot,
    coverage_state_msg,
    stamp,
    step_nanoseconds,
)
from fodiff_ros.errors import MessageError

pytestmark = pytest.mark.ros

DT_NS = step_nanoseconds(0.004)


def _coverage() -> tuple[CoverageState, CoverageSnapshot]:
    """CoverageState(0) of the static scenario with a bump of pollutant, and its snapshot."""
    scenario = Scenario()
    sensors = np.linspace(0.0, 3.0, (scenario.field.nx - 1) * (scenario.field.ny - 1))
    positions = dict(enumerate(scenario.robots.positions()))
    snapshot = CoordinatorStep(scenario).update(0, sensors, positions)
    return coverage_state_msg(snapshot, DT_NS), snapshot


def test_stamp_writes_integer_nanoseconds_of_the_step() -> None:
    message = FieldState()
    stamp(message.header, 1501, DT_NS)  # 6.004 s
    assert (message.header.stamp.sec, message.header.stamp.nanosec) == (6, 4_000_000)
    assert message.header.frame_id == "map"


def test_an_own_cell_snapshot_holds_the_sent_cell_bit_for_bit() -> None:
    message, sent = _coverage()
    received = coverage_snapshot(message, 0.004)
    for robot_id in range(4):
        own = coverage_snapshot(message, 0.004, robot_id)
        assert [cell.robot_id for cell in own.cells] == [robot_id]
        assert (own.step, own.t, own.refreshed, own.unit) == (
            received.step, received.t, received.refreshed, received.unit
        )
        cell, expected = own.cell(robot_id), received.cell(robot_id)
        assert cell.centroid == expected.centroid == sent.cell(robot_id).centroid
        assert (cell.mass, cell.mean) == (expected.mass, expected.mean)
        assert np.array_equal(expected.polygon, sent.cell(robot_id).polygon)
        assert cell.polygon.shape == (0, 2)  # the actuator does not use it
        assert not cell.polygon.flags.writeable


def test_the_own_cell_of_a_robot_the_coordinator_dropped_is_absent() -> None:
    message, _ = _coverage()
    message.cells = message.cells[:2]
    with pytest.raises(KeyError, match="robot 3"):
        coverage_snapshot(message, 0.004, 3).cell(3)


def test_an_own_cell_snapshot_checks_the_unit_and_its_cell_only() -> None:
    message, _ = _coverage()
    message.cells[0].polygon = np.array([0.0, 0.0, 0.5, math.nan, 0.0, 0.5])  # unused by robots
    assert coverage_snapshot(message, 0.004, 0).cell(0).polygon.shape == (0, 2)
    with pytest.raises(MessageError, match="polygon of robot 0 is not finite"):
        coverage_snapshot(message, 0.004)
    message.cells[1].centroid.x = math.nan
    assert coverage_snapshot(message, 0.004, 0).cell(0).robot_id == 0  # another robot's cell
    with pytest.raises(MessageError, match=r"centroid\.x = nan is not finite"):
        coverage_snapshot(message, 0.004, 1)
    message.unit = "furlongs"
    with pytest.raises(MessageError, match="unit 'furlongs' is not one of"):
        coverage_snapshot(message, 0.004, 0)
