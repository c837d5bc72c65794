"""ActuatorBatch (the headless driver's) gives bit for bit one ActuatorStep per robot, and so
do the rows of a SharedBatch (the actuator nodes' of one process)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError, StepOrderError
from fodiff_core.scenario import Scenario, preset, swarm
from fodiff_core.system import (
    ActuatorBatch,
    ActuatorCore,
    ActuatorStep,
    CoordinatorStep,
    CoverageSnapshot,
    FieldStep,
    RejoinedActuator,
    SharedBatch,
)

STEPS = 150


def _scenario(enabled: bool) -> Scenario:
    base = swarm(preset("static"), 9)
    return dataclasses.replace(
        base,
        run=dataclasses.replace(base.run, duration=STEPS * base.field.dt),
        control=dataclasses.replace(base.control, enabled=enabled, t_on=0.2),
    )


Cores = Callable[[Scenario], Sequence[ActuatorCore]]


def _own(scenario: Scenario) -> list[ActuatorCore]:
    """One ActuatorStep per robot (in a RejoinedActuator from step 0), as between processes."""
    return [RejoinedActuator(scenario, i, 0) for i in range(scenario.robots.count)]


def _shared(scenario: Scenario) -> list[ActuatorCore]:
    """The rows of one SharedBatch, as the actuator nodes of one process step them."""
    batch = SharedBatch(scenario)
    return [batch.row(i) for i in range(scenario.robots.count)]


def _lockstep(
    scenario: Scenario,
    lost: dict[int, int],
    cores: Cores = _own,
    rejoined: dict[int, int] | None = None,
) -> dict[str, np.ndarray]:
    """The lockstep loop with one actuator core per robot, as the ROS graph runs it.

    A lost robot's core is no longer called from its loss step on; one that rejoins gets a
    fresh RejoinedActuator at its rejoin step, as its restarted node does.
    """
    count = scenario.robots.count
    field, coordinator = FieldStep(scenario, STEPS), CoordinatorStep(scenario)
    actuators = list(cores(scenario))
    states = {actuator.robot_id: actuator.state() for actuator in actuators}
    recorder = driver.SeriesRecorder(STEPS, count)
    for k in range(STEPS + 1):
        for robot_id, start in (rejoined or {}).items():
            if start == k:
                actuators[robot_id] = RejoinedActuator(scenario, robot_id, k)
                states[robot_id] = actuators[robot_id].state()
        live = [
            a
            for a in actuators
            if k < lost.get(a.robot_id, k + 1) or k >= (rejoined or {}).get(a.robot_id, k + 1)
        ]
        snapshot = field.state()
        coverage = coordinator.update(
            k, snapshot.sensors, {a.robot_id: states[a.robot_id].position for a in live}
        )
        commands = [actuator.control_from(coverage) for actuator in live]
        recorder.record(snapshot, coverage, commands)
        if k == STEPS:
            break
        states.update({a.robot_id: a.advance() for a in live})
        field.advance(commands)
    result = recorder.result(scenario)
    return {
        "positions": result.positions,
        "centroids": result.centroids,
        "spray_rates": result.spray_rates,
        "amount": result.amount,
        "l2_norm": result.l2_norm,
    }


@pytest.mark.parametrize("enabled", [True, False], ids=["controlled", "uncontrolled"])
@pytest.mark.parametrize("lost", [{}, {4: 60}], ids=["all", "robot 4 lost"])
def test_headless_driver_equals_one_actuator_step_per_robot_exactly(
    enabled: bool, lost: dict[int, int]
) -> None:
    scenario = _scenario(enabled)
    expected = _lockstep(scenario, lost)
    result = driver.run(scenario, lost=lost)
    for name in ("positions", "centroids", "spray_rates", "amount", "l2_norm"):
        assert np.array_equal(getattr(result, name), expected[name], equal_nan=True), name
    assert bool(np.isnan(result.positions[-1, 4]).all()) is bool(lost)
    if enabled:
        assert np.nanmin(result.spray_rates) < 0.0


def test_batch_states_are_those_of_each_actuator_step() -> None:
    scenario = _scenario(True)
    batch = ActuatorBatch(scenario)
    singles = [ActuatorStep(scenario, robot_id) for robot_id in range(9)]
    assert batch.states() == {single.robot_id: single.state() for single in singles}
    coverage = CoordinatorStep(scenario).update(
        0,
        FieldStep(scenario).state().sensors,
        {i: s.state().position for i, s in enumerate(singles)},
    )
    with pytest.raises(StepOrderError, match="coverage for step 1; the robots are at step 0"):
        batch.control(1, coverage, range(9))
    with pytest.raises(StepOrderError, match="advance at step 0 before control"):
        batch.advance()


@pytest.mark.parametrize("enabled", [True, False], ids=["controlled", "uncontrolled"])
@pytest.mark.parametrize(
    ("lost", "rejoined"),
    [({}, {}), ({4: 60}, {}), ({4: 60, 7: 0}, {4: 100})],
    ids=["all", "robot 4 lost", "robot 7 never, robot 4 lost and rejoined"],
)
def test_rows_of_a_shared_batch_equal_one_actuator_step_per_robot_exactly(
    enabled: bool, lost: dict[int, int], rejoined: dict[int, int]
) -> None:
    scenario = _scenario(enabled)
    expected = _lockstep(scenario, lost, _own, rejoined)
    shared = _lockstep(scenario, lost, _shared, rejoined)
    headless = driver.run(scenario, lost=lost, rejoined=rejoined)
    for name, series in expected.items():
        assert np.array_equal(shared[name], series, equal_nan=True), name
        assert np.array_equal(getattr(headless, name), series, equal_nan=True), name
    if enabled:  # guard: the robots moved and sprayed, so the identity is not of zeros
        assert np.nanmin(expected["spray_rates"]) < 0.0
        assert not np.array_equal(expected["positions"][-1, 0], expected["positions"][0, 0])
    if rejoined:
        assert np.isnan(expected["positions"][60:100, 4]).all()
        assert not np.isnan(expected["positions"][100:, 4]).any()


def _coverage(scenario: Scenario, step: int = 0) -> CoverageSnapshot:
    positions = dict(enumerate(scenario.robots.positions()))
    return CoordinatorStep(scenario).update(step, FieldStep(scenario).state().sensors, positions)


def test_a_shared_batch_steps_each_coverage_state_once_and_refuses_disorder() -> None:
    scenario = _scenario(True)
    batch = SharedBatch(scenario)
    rows = [batch.row(i) for i in range(9)]
    with pytest.raises(ParameterError, match="robot_id = 3: this shared batch gave its row"):
        batch.row(3)
    assert [row.state() for row in rows] == [ActuatorStep(scenario, i).state() for i in range(9)]
    with pytest.raises(StepOrderError, match="robot 0: state of step 1; the shared batch is at"):
        batch.state(0, 1)
    coverage = _coverage(scenario)
    with pytest.raises(StepOrderError, match="robot 0: advance at step 0 before control"):
        rows[0].advance()
    first = rows[0].control_from(coverage)
    with pytest.raises(StepOrderError, match="robot 0: control called twice at step 0"):
        rows[0].control_from(coverage)
    with pytest.raises(StepOrderError, match="robot 1: another CoverageState for step 0"):
        rows[1].control_from(_coverage(scenario))
    assert rows[2].control_from(coverage).robot_id == 2
    assert rows[0].advance().step == 1
    assert rows[1].state().step == 0  # the row not yet advanced still reads its step
    rows[2].advance()
    with pytest.raises(StepOrderError, match="robot 2: coverage for step 0; the robot is at"):
        rows[2].control_from(coverage)
    assert first == RejoinedActuator(scenario, 0, 0).control_from(coverage)
