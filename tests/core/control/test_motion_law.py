"""The FOPI motion law (eqs. 19-20, 23) driving a second-order robot."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from fodiff_core.control import MotionGains, Robot, RobotParams

Drive = Callable[..., dict[str, np.ndarray]]  # the `drive` fixture (conftest.py)

DT = 0.004
START = (0.33, 0.33)
TARGET = np.array([0.7, 0.6])


def _robot(motion: MotionGains, t_on: float = 0.0, dt: float = DT) -> Robot:
    return Robot(RobotParams(motion=motion, t_on=t_on), dt, START)


@pytest.mark.parametrize(
    ("form", "mass"),
    [("plain", 1.0), ("mass", 2.0)],
)
def test_robot_converges_to_fixed_target_under_theorem_1(drive: Drive, form: str, mass: float):
    # Theorem 1: hp > hi > 0, hv = 1; the paper's beta = 0.9. 20 s from |e| = 0.46.
    robot = _robot(MotionGains(hp=6.0, hi=1.0, hv=1.0, beta=0.9, form=form))
    run = drive(robot, round(20.0 / DT), TARGET, mass=mass)
    errors = np.linalg.norm(run["positions"] - TARGET, axis=1)
    assert errors[-1] < 1e-3
    assert np.linalg.norm(run["velocities"][-1]) < 1e-3


def test_integer_pi_matches_running_trapezoid_sum_to_round_off(drive: Drive):
    hp, hi, hv, t_on, steps = 6.0, 1.0, 1.0, 0.1, 1000
    robot = _robot(MotionGains(hp=hp, hi=hi, hv=hv, beta=1.0), t_on=t_on)
    run = drive(robot, steps, TARGET)

    # independent integer PI: trapezoid running sum from t_on, semi-implicit Euler
    x, v = np.array(START), np.zeros(2)
    integral, previous = np.zeros(2), None
    positions = [x]
    for k in range(steps):
        u = np.zeros(2)
        if k * DT >= t_on - 1e-12:
            error = TARGET - x
            if previous is not None:
                integral = integral + DT * (previous + error) / 2
            previous = error
            u = hp * error + hi * integral - hv * v
        v = v + DT * u
        x = x + DT * v
        positions.append(x)
    np.testing.assert_allclose(run["positions"], np.array(positions), rtol=0, atol=1e-13)


def test_zero_integral_gain_is_the_pure_proportional_law(drive: Drive):
    hp, hv, steps = 6.0, 1.0, 800
    run = drive(_robot(MotionGains(hp=hp, hi=0.0, hv=hv, beta=0.6)), steps, TARGET)
    x, v = np.array(START), np.zeros(2)
    for k in range(steps):
        u = hp * (TARGET - x) - hv * v
        np.testing.assert_array_equal(run["motion"][k], u)
        v = v + DT * u
        x = x + DT * v
    np.testing.assert_array_equal(run["positions"][-1], x)


def test_mass_form_with_constant_mass_equals_plain_form_with_scaled_gains(drive: Drive):
    mass, steps = 2.5, 600
    scaled = drive(_robot(MotionGains(hp=6.0 * mass, hi=1.0 * mass)), steps, TARGET)
    massed = drive(_robot(MotionGains(hp=6.0, hi=1.0, form="mass")), steps, TARGET, mass=mass)
    np.testing.assert_allclose(massed["positions"], scaled["positions"], rtol=0, atol=1e-13)


def _p_law_error(t: float, hp: float, hv: float) -> float:
    """Closed form e(t)/e(0) of e'' + hv e' + hp e = 0, e'(0) = 0 (underdamped)."""
    omega = math.sqrt(hp - hv**2 / 4)
    return math.exp(-hv * t / 2) * (math.cos(omega * t) + hv / (2 * omega) * math.sin(omega * t))


def test_p_law_converges_at_first_order_to_the_damped_oscillator(drive: Drive):
    # semi-implicit Euler is first order; reference: the closed-form damped oscillator
    hp, hv, horizon = 6.0, 1.0, 3.0
    exact = START + (TARGET - START) * (1 - _p_law_error(horizon, hp, hv))
    steps = np.array([75, 150, 300, 600])
    errors = []
    for n in steps:
        robot = _robot(MotionGains(hp=hp, hi=0.0, hv=hv), dt=horizon / n)
        errors.append(np.linalg.norm(drive(robot, int(n), TARGET)["positions"][-1] - exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 1.0) < 0.25), orders


def test_fopi_robot_self_converges_at_first_order(drive: Drive):
    # with beta = 0.9 the trapezoid integral is O(dt^2); Euler limits the robot to O(dt)
    horizon = 3.0
    finals = []
    for n in (100, 200, 400, 800):
        robot = _robot(MotionGains(beta=0.9), t_on=0.0, dt=horizon / n)
        finals.append(drive(robot, n, TARGET)["positions"][-1])
    diffs = [np.linalg.norm(finals[i] - finals[i + 1]) for i in range(3)]
    orders = np.log2(np.array(diffs[:-1]) / np.array(diffs[1:]))
    assert np.all(np.abs(orders - 1.0) < 0.25), orders
