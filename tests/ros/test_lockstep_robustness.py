"""Hostile messages are rejected and counted; lost robots are dropped; the run goes on."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fodiff_bringup.bag import messages, read_run, records
from fodiff_bringup.launch import run_in_process
from fodiff_core import driver
from fodiff_msgs.msg import CoverageState, FieldState, SprayCommand
from fodiff_ros.graph import (
    COORDINATOR_NODE,
    COVERAGE_STATE_TOPIC,
    FIELD_NODE,
    FIELD_STATE_TOPIC,
    actuator_node,
    spray_topic,
)
from fodiff_ros.qos import LOCKSTEP
from fodiff_testing.runs import assert_identical, headless, short
from rclpy.context import Context
from rclpy.node import Node
from rclpy.serialization import serialize_message

pytestmark = pytest.mark.ros


FULL_FIELD = serialize_message(FieldState(nx=30, ny=30, concentration=[1.0] * 841))


class HostilePeer(Node):
    """Publishes malformed lockstep messages every few milliseconds during the run."""

    def __init__(self, context: Context) -> None:
        super().__init__("hostile_peer", context=context)
        self.sprays = self.create_publisher(SprayCommand, spray_topic(0), LOCKSTEP)
        self.fields = self.create_publisher(FieldState, FIELD_STATE_TOPIC, LOCKSTEP)
        self.coverage = self.create_publisher(CoverageState, COVERAGE_STATE_TOPIC, LOCKSTEP)
        self.sent = 0
        self.create_timer(0.003, self._attack)

    def _attack(self) -> None:
        kind = self.sent % 7
        if kind == 0:  # not a number
            self.sprays.publish(SprayCommand(robot_id=0, rate=math.nan))
        elif kind == 1:  # a spray that would add pollutant
            self.sprays.publish(SprayCommand(robot_id=0, rate=5.0))
        elif kind == 2:  # another robot's command on robot 0's topic
            self.sprays.publish(SprayCommand(robot_id=3, rate=-1.0))
        elif kind == 3:  # a field of the wrong size
            self.fields.publish(FieldState(nx=30, ny=30, concentration=[1.0, 2.0]))
        elif kind == 4:  # an unknown unit
            self.coverage.publish(CoverageState(unit="furlongs"))
        elif kind == 5:  # bytes that are no SprayCommand at all
            self.sprays.publish(b"\x00\x01\x00\x00\xff")
        else:  # a FieldState cut short in its concentrations
            self.fields.publish(FULL_FIELD[: len(FULL_FIELD) // 2])
        self.sent += 1


def test_hostile_messages_are_rejected_counted_and_change_nothing(tmp_path: Path) -> None:
    peers: list[HostilePeer] = []

    def hostile(context: Context) -> list[Any]:
        peers.append(HostilePeer(context))
        return peers

    bag = tmp_path / "bag"
    # Over DDS, as between processes: on the local bus the nodes hear only each other.
    outcome = run_in_process(
        short("static"), bag=bag, extra_nodes=hostile, wall_timeout=120.0, intra_process=False
    )
    assert outcome.complete, outcome.failures
    assert outcome.failures == []
    assert peers[0].sent > 20
    assert outcome.rejected[FIELD_NODE] > 0  # the sprays
    assert outcome.rejected[COORDINATOR_NODE] > 0  # the fields
    assert all(outcome.rejected[actuator_node(i)] > 0 for i in range(4))  # the coverage
    assert_identical(outcome.result, headless("static"))
    # The bag kept recording through the attack and still replays into the same run.
    assert_identical(read_run(bag, short("static")), headless("static"))
    # It holds the undecodable bytes as they came; the tools that print messages skip them.
    assert sum(1 for _ in messages(bag)) < sum(1 for _ in records(bag))


def test_robot_that_never_appears_is_declared_lost_and_the_run_goes_on() -> None:
    scenario = short("static")
    outcome = run_in_process(
        scenario,
        robots=[0, 1, 2],
        node_options={"lockstep.timeout": 1.0, "lockstep.startup_timeout": 3.0},
        wall_timeout=120.0,
    )
    assert outcome.complete, outcome.failures
    assert outcome.failures == []
    reference = driver.run(scenario, lost={3: 0})
    assert_identical(outcome.result, reference)
    assert np.isnan(outcome.result.positions[:, 3]).all()
    # The three robots left cover the whole square: robot 3's share goes to the others.
    assert not np.array_equal(reference.centroids[:, :3], headless("static").centroids[:, :3])


def test_realtime_factor_paces_the_field_without_changing_the_numbers() -> None:
    fields: list[Any] = []
    outcome = run_in_process(
        short("static"),
        node_options={"realtime_factor": 1.0},
        wall_timeout=120.0,
        on_built=lambda graph: fields.extend(n for n in graph if n.get_name() == FIELD_NODE),
    )
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, headless("static"))
    assert fields[0].paced_steps > 0  # it held steps back to follow the wall clock
