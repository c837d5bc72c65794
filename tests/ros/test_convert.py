"""Message conversions: stamps in place, an actuator's own cell, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fodiff_core.scenario import Scenario
from fodiff_core.system import CoordinatorStep, CoverageSnapshot
from fodiff_msgs.msg import CoverageState, FieldState
from fodiff_ros.convert import (
    coverage_cell,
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


def test_coverage_cell_is_the_snapshot_cell_bit_for_bit() -> None:
    message, sent = _coverage()
    received = coverage_snapshot(message, 0.004)
    for robot_id in range(4):
        cell = coverage_cell(message, robot_id)
        assert cell is not None
        expected = received.cell(robot_id)
        assert cell.centroid == expected.centroid == sent.cell(robot_id).centroid
        assert (cell.mass, cell.mean) == (expected.mass, expected.mean)
        assert np.array_equal(cell.polygon, sent.cell(robot_id).polygon)
        assert not cell.polygon.flags.writeable


def test_coverage_cell_of_a_robot_the_coordinator_dropped_is_none() -> None:
    message, _ = _coverage()
    message.cells = message.cells[:2]
    assert coverage_cell(message, 3) is None


def test_coverage_cell_rejects_a_bad_unit_and_a_bad_own_cell() -> None:
    message, _ = _coverage()
    message.cells[1].centroid.x = math.nan
    with pytest.raises(MessageError, match=r"centroid\.x = nan is not finite"):
        coverage_cell(message, 1)
    message.unit = "furlongs"
    with pytest.raises(MessageError, match="unit 'furlongs' is not one of"):
        coverage_cell(message, 0)
