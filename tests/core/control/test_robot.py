"""The Robot step object: t_on, the integrals' start, the lockstep call order."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from fodiff_core.control import (
    PAPER_PARAMS,
    MotionGains,
    Robot,
    RobotParams,
    SprayGains,
)
from fodiff_core.errors import StepOrderError
from fodiff_core.fractional import ExactHistory, SOEHistory

Drive = Callable[..., dict[str, np.ndarray]]  # the `drive` fixture (conftest.py)

DT = 0.004
START = (0.33, 0.66)


def test_before_t_on_no_force_no_spray_and_integrals_untouched(drive: Drive):
    robot = Robot(RobotParams(t_on=1.0), DT, START)
    run = drive(robot, 250, (0.9, 0.1), mass=3.0, mean=2.0)  # t_0 .. t_249 < 1.0
    assert np.all(run["motion"] == 0.0)
    assert np.all(run["spray"] == 0.0)
    np.testing.assert_array_equal(run["positions"], np.tile(START, (251, 1)))
    np.testing.assert_array_equal(robot.motion_integral, [0.0, 0.0])
    assert robot.spray_integral == 0.0
    assert robot.sprayed == 0.0


def test_control_starts_at_t_on_with_the_integrals_first_sample():
    # t_on = 1.0 is step 250 with dt = 0.004 (250 * 0.004 rounds to 1.0)
    hpr, hir, gamma, mean = 10.0, 15.0, 0.7, 0.2
    params = RobotParams(spray=SprayGains(hpr=hpr, hir=hir, gamma=gamma), t_on=1.0)
    robot = Robot(params, DT, START)
    centroid = np.array([0.5, 0.5])
    rates = []
    for _ in range(253):
        command = robot.control(robot.t, centroid, 1.0, mean)
        robot.advance(command.motion)
        rates.append(command.spray_rate)
    assert rates[249] == 0.0
    # at t_on the integral is 0, after it mean * (t - t_on)^gamma / Gamma(1 + gamma)
    lag = DT * np.arange(3)
    expected = -hpr * mean - hir * mean * lag**gamma / math.gamma(1 + gamma)
    np.testing.assert_allclose(rates[250:], expected, rtol=1e-12)


def test_first_motion_input_at_t_on_is_the_proportional_term():
    robot = Robot(RobotParams(motion=MotionGains(hp=6.0, hi=1.0), t_on=0.0), DT, START)
    command = robot.control(0.0, (0.5, 0.5), 1.0, 0.0)
    np.testing.assert_allclose(command.motion, 6.0 * (np.array([0.5, 0.5]) - START), rtol=1e-15)


def test_control_twice_in_one_step_is_refused():
    robot = Robot(RobotParams(), DT, START)
    robot.control(0.0, START, 1.0, 0.0)
    with pytest.raises(StepOrderError, match="control called twice at step 0"):
        robot.control(0.0, START, 1.0, 0.0)


def test_advance_before_control_is_refused():
    robot = Robot(RobotParams(), DT, START)
    with pytest.raises(StepOrderError, match="advance called at step 0 before control"):
        robot.advance((0.0, 0.0))


def test_control_at_a_time_other_than_the_robots_is_refused():
    robot = Robot(RobotParams(), DT, START)
    robot.advance(robot.control(0.0, START, 1.0, 0.0).motion)
    assert robot.step == 1
    assert robot.t == DT
    with pytest.raises(StepOrderError, match=r"t_k = 0\.008 is not the robot's time 0\.004"):
        robot.control(2 * DT, START, 1.0, 0.0)


def test_paper_presets_hold_the_papers_gains():
    static, moving = PAPER_PARAMS["static"], PAPER_PARAMS["moving"]
    gains = (static.motion.hp, static.motion.hi, static.motion.hv, static.motion.beta)
    assert gains == (6.0, 1.0, 1.0, 0.9)
    assert (static.spray.hpr, static.spray.hir, static.spray.gamma) == (10.0, 15.0, 0.7)
    assert (moving.motion.hp, moving.motion.beta) == (9.0, 0.9)
    assert (moving.spray.hpr, moving.spray.hir, moving.spray.gamma) == (10.0, 10.0, 0.5)
    assert static.t_on == moving.t_on == 1.0
    assert math.isinf(static.spray.capacity)


def test_soe_history_reproduces_the_exact_history_trajectory(drive: Drive):
    def run(history: ExactHistory | SOEHistory) -> dict[str, np.ndarray]:
        params = RobotParams(
            motion=MotionGains(history=history), spray=SprayGains(history=history), t_on=0.2
        )
        return drive(Robot(params, DT, START), 750, (0.7, 0.2), mass=1.0, mean=0.3)

    exact, soe = run(ExactHistory()), run(SOEHistory(tolerance=1e-10, t_max=10.0))
    assert np.max(np.abs(exact["positions"][-1] - START)) > 0.2  # it did travel
    np.testing.assert_allclose(soe["positions"], exact["positions"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(soe["spray"], exact["spray"], rtol=1e-8)
