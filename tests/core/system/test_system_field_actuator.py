"""FieldStep and ActuatorStep: snapshots, order independence, control start, step order."""

import dataclasses
import math

import numpy as np
import pytest
from fodiff_core.errors import ParameterError, StepOrderError
from fodiff_core.scenario import PRESETS, Scenario
from fodiff_core.system import ActuatorStep, FieldStep, SprayCommandData
from fodiff_core.system.builders import point_sources


def _advance(field, steps, commands=()):
    for _ in range(steps):
        field.advance([dataclasses.replace(c, step=field.step) for c in commands])


def test_field_snapshot_at_t0_is_empty_with_841_sensors():
    snapshot = FieldStep(Scenario()).state()
    assert (snapshot.step, snapshot.t, snapshot.nx, snapshot.ny) == (0, 0.0, 30, 30)
    assert snapshot.sensors.shape == (841,)
    assert snapshot.sensors.dtype == np.float64
    assert not snapshot.sensors.flags.writeable
    assert snapshot.amount == 0.0


def test_field_injects_the_source_amount_of_the_first_step():
    field = FieldStep(Scenario())
    field.advance([])
    state = field.state()
    assert (state.step, state.t) == (1, 0.004)
    # one L1 step of D^{alpha,lam} M = 20 e^{-t}: M_1 = 20 e^{-dt} / c0
    alpha, dt = 0.7, 0.004
    c0 = dt ** (-alpha) / math.gamma(2 - alpha)
    assert state.amount == pytest.approx(20.0 * math.exp(-dt) / c0, rel=1e-12)


def test_field_sums_sprays_in_robot_order_whatever_their_arrival_order():
    commands = [
        SprayCommandData(0, robot_id, (0.3 + 0.1 * robot_id, 0.2 + 0.05 * robot_id), -0.3)
        for robot_id in range(4)
    ]
    forward, backward = FieldStep(Scenario()), FieldStep(Scenario())
    _advance(forward, 5)
    _advance(backward, 5)
    forward.advance([dataclasses.replace(c, step=5) for c in commands])
    backward.advance([dataclasses.replace(c, step=5) for c in commands[::-1]])
    assert np.array_equal(forward.state().sensors, backward.state().sensors)
    assert forward.state().wasted == backward.state().wasted
    assert forward.state().wasted > 0.0


def test_field_refuses_commands_of_another_step_or_duplicates():
    field = FieldStep(Scenario())
    with pytest.raises(StepOrderError, match="spray command of robot 1 is for step 3"):
        field.advance([SprayCommandData(3, 1, (0.5, 0.5), 0.0)])
    twice = [SprayCommandData(0, 1, (0.5, 0.5), 0.0)] * 2
    with pytest.raises(StepOrderError, match="several spray commands"):
        field.advance(twice)


def test_actuator_starts_at_its_initial_position_and_holds_it_before_t_on():
    actuator = ActuatorStep(Scenario(), 2)
    assert actuator.state().position == (0.66, 0.33)
    for k in range(250):
        command = actuator.control(k, (0.9, 0.9), 1.0, 5.0)
        assert command.rate == 0.0
        assert command.position == (0.66, 0.33)
        state = actuator.advance()
    assert (state.step, state.position, state.velocity) == (250, (0.66, 0.33), (0.0, 0.0))


def test_actuator_sprays_the_fopi_rate_from_t_on_and_moves_towards_the_centroid():
    actuator = ActuatorStep(Scenario(), 0)
    for k in range(250):
        actuator.control(k, (0.33, 0.33), 0.0, 0.0)
        actuator.advance()
    command = actuator.control(250, (0.5, 0.33), 1.0, 0.02)
    # eq. (28) at its first sample: the RL integral of one sample at t = 0 is 0
    assert command.rate == pytest.approx(-10.0 * 0.02, rel=1e-12)
    assert command.position == (0.33, 0.33)
    state = actuator.advance()
    assert state.velocity[0] > 0.0
    assert state.velocity[1] == 0.0
    assert state.sprayed == pytest.approx(0.2 * 0.004, rel=1e-12)


def test_uncontrolled_actuator_never_moves_or_sprays():
    actuator = ActuatorStep(PRESETS["static_uncontrolled"], 3)
    for k in range(300):
        assert actuator.control(k, (0.1, 0.1), 1.0, 10.0).rate == 0.0
        state = actuator.advance()
    assert (state.position, state.sprayed) == ((0.66, 0.66), 0.0)


def test_actuator_refuses_calls_out_of_order():
    actuator = ActuatorStep(Scenario(), 0)
    with pytest.raises(StepOrderError, match="advance at step 0 before control"):
        actuator.advance()
    with pytest.raises(StepOrderError, match="coverage for step 4; the robot is at step 0"):
        actuator.control(4, (0.5, 0.5), 0.0, 0.0)
    actuator.control(0, (0.5, 0.5), 0.0, 0.0)
    with pytest.raises(StepOrderError, match="control called twice at step 0"):
        actuator.control(0, (0.5, 0.5), 0.0, 0.0)


def test_actuator_id_must_name_a_robot_of_the_scenario():
    with pytest.raises(ParameterError, match=r"robot_id = 4 is outside the allowed range \[0, 3\]"):
        ActuatorStep(Scenario(), 4)



def test_field_settles_nothing_after_its_last_step_when_the_source_leaves_next():
    moving = PRESETS["moving"]
    scenario = dataclasses.replace(  # a fast circle that dips below y = 0
        moving, source=dataclasses.replace(moving.source, cx=0.5, cy=0.2, radius=0.3, period=0.4)
    )
    path = point_sources(scenario)[0].path
    dt = scenario.field.dt
    last = next(k for k in range(1000) if path.position((k + 1) * dt)[1] < 0.0)
    field = FieldStep(scenario, n_steps=last)
    _advance(field, last - 1)
    field.settle()  # prepares step `last`, the source still inside
    field.advance([])
    assert field.step == last
    field.settle()  # nothing to prepare: the run ends here
    with pytest.raises(ParameterError, match="leaves the unit square"):
        FieldStep(scenario, n_steps=last + 1)
