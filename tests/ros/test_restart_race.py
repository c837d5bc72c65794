"""The race of a restart faster than its old self's loss, forced on an actuator node: the
restart announced before the kept CoverageStates reached it, so it stepped them as its old self
had, then met the loss (a CoverageState without its cell). It rejoins at the coordinator's
rejoin step, whether that came before the loss or after it, with fresh memory."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from fodiff_actuator.actuator_node import ActuatorNode, Phase
from fodiff_bringup.graph import overrides
from fodiff_core.scenario import preset
from fodiff_core.sensing import FieldReadings
from fodiff_core.system import (
    CoordinatorStep,
    CoverageSnapshot,
    RejoinedActuator,
    SprayCommandData,
    rejoin_step,
)
from fodiff_ros.events import EventKind, RunEventData
from fodiff_ros.graph import COORDINATOR_NODE, FIELD_NODE
from fodiff_ros.lockstep_node import EXIT_FAILED, STATE_WAIT

pytestmark = pytest.mark.ros

SCENARIO = preset("static")
ROBOT = 2
TIMEOUT = 2.0
LOST = 262  # the coordinator's loss step of the old robot: control is on (t_on = 1 s)
REJOIN = rejoin_step(SCENARIO, LOST)  # the announcement was held until the loss
END = REJOIN + 40


def _coverage() -> list[CoverageSnapshot]:
    """The coordinator's CoverageStates 0..END-1: robot ROBOT missing in [LOST, REJOIN)."""
    coordinator = CoordinatorStep(SCENARIO)
    nx, ny = FieldReadings.of(SCENARIO).subdivisions
    rng = np.random.default_rng(14)
    starts = dict(enumerate(SCENARIO.robots.positions()))
    snapshots = []
    for k in range(END):
        sensors = rng.uniform(0.0, 2.0, size=(nx - 1) * (ny - 1))
        live = {i: p for i, p in starts.items() if i != ROBOT or not LOST <= k < REJOIN}
        snapshots.append(coordinator.update(k, sensors, live))
    return snapshots


def _restart(context: Any) -> tuple[ActuatorNode, list[SprayCommandData]]:
    """Robot ROBOT's restart, announced before any kept CoverageState came (so: stepping)."""
    node = ActuatorNode(
        context=context,
        parameter_overrides=overrides(SCENARIO.to_parameters())
        + overrides({"robot_id": ROBOT, "duplicate_check": 0.0, "lockstep.timeout": TIMEOUT}),
    )
    sprays: list[SprayCommandData] = []

    def send(publisher: Any, snapshot: Any, build: Any, *args: Any) -> None:
        if isinstance(snapshot, SprayCommandData):
            sprays.append(snapshot)

    node.send = send  # type: ignore[method-assign]
    assert (node.phase, node.core.step) == (Phase.STEPPING, 0)
    return node, sprays


def _grant(step: int, node: str = COORDINATOR_NODE) -> RunEventData:
    return RunEventData(EventKind.REJOINED, node, ROBOT, step, detail="announced itself again")


@pytest.mark.parametrize("granted_before_the_loss", [True, False])
def test_a_restart_that_stepped_kept_coverage_rejoins_at_its_step_with_fresh_memory(
    rclpy_context: Any, granted_before_the_loss: bool
) -> None:
    coverage = _coverage()
    node, sprays = _restart(rclpy_context)
    try:
        for snapshot in coverage[:LOST]:  # its old self's cells, kept by the coordinator
            node._on_coverage(snapshot)
        assert (node.phase, node.core.step, len(sprays)) == (Phase.STEPPING, LOST, LOST)
        node._on_event(_grant(REJOIN - SCENARIO.cvt_steps * 4))  # an earlier rejoin's, kept
        node._on_event(_grant(REJOIN, FIELD_NODE))  # the field's echo decides nothing
        if granted_before_the_loss:
            node._on_event(_grant(REJOIN))
        node._on_coverage(coverage[LOST])  # the loss of its old self
        if not granted_before_the_loss:
            assert node.phase is Phase.UNCOVERED
            node._tick()
            assert not node.finished  # it waits for its rejoin step
            node._on_event(_grant(REJOIN))
        assert (node.phase, node.core.step) == (Phase.STEPPING, REJOIN)
        for snapshot in coverage[LOST + 1 :]:
            node._on_coverage(snapshot)
        fresh = RejoinedActuator(SCENARIO, ROBOT, REJOIN)
        expected = []
        for snapshot in coverage[REJOIN:]:
            expected.append(fresh.control_from(snapshot))
            fresh.advance()
        assert sprays[LOST:] == expected  # nothing of the steps it took for its old self
        assert not node.finished
    finally:
        node.destroy_node()


def test_a_robot_declared_lost_and_given_no_rejoin_step_ends(rclpy_context: Any) -> None:
    coverage = _coverage()
    node, _ = _restart(rclpy_context)
    try:
        for snapshot in coverage[: LOST + 1]:
            node._on_coverage(snapshot)
        assert node.phase is Phase.UNCOVERED
        node._last_progress -= STATE_WAIT * TIMEOUT + 0.1
        node._tick()
        assert (node.finished, node.exit_code) == (True, EXIT_FAILED)
    finally:
        node.destroy_node()
