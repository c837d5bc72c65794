"""ActuatorBatch (the headless driver's) gives bit for bit one ActuatorStep per robot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import StepOrderError
from fodiff_core.scenario import Scenario, preset, swarm
from fodiff_core.system import ActuatorBatch, ActuatorStep, CoordinatorStep, FieldStep

STEPS = 150


def _scenario(enabled: bool) -> Scenario:
    base = swarm(preset("static"), 9)
    return dataclasses.replace(
        base,
        run=dataclasses.replace(base.run, duration=STEPS * base.field.dt),
        control=dataclasses.replace(base.control, enabled=enabled, t_on=0.2),
    )


def _one_step_per_robot(scenario: Scenario, lost: dict[int, int]) -> dict[str, np.ndarray]:
    """The lockstep loop with one ActuatorStep per robot, as one process per node runs it."""
    count = scenario.robots.count
    field, coordinator = FieldStep(scenario, STEPS), CoordinatorStep(scenario)
    actuators = [ActuatorStep(scenario, robot_id) for robot_id in range(count)]
    states = {actuator.robot_id: actuator.state() for actuator in actuators}
    recorder = driver.SeriesRecorder(STEPS, count)
    for k in range(STEPS + 1):
        live = [a for a in actuators if k < lost.get(a.robot_id, k + 1)]
        snapshot = field.state()
        coverage = coordinator.update(
            k, snapshot.sensors, {a.robot_id: states[a.robot_id].position for a in live}
        )
        commands = []
        for actuator in live:
            cell = coverage.cell(actuator.robot_id)
            commands.append(actuator.control(k, cell.centroid, cell.mass, cell.mean))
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
    expected = _one_step_per_robot(scenario, lost)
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
