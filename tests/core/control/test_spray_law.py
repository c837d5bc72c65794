"""The FOPI spray law (eq. 26): sign, closed forms, special cases, capacity."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from fodiff_core.control import Robot, RobotParams, SprayGains, SprayLaw

Drive = Callable[..., dict[str, np.ndarray]]  # the `drive` fixture (conftest.py)

DT = 0.01


def _rate(law: SprayLaw, mean: float) -> float:
    """The rate of a law of one robot (a batch of one) for the mean ``mean``."""
    return float(law.rate(np.array([mean]))[0])


def _means(steps: int) -> np.ndarray:
    t = DT * np.arange(steps)
    return 0.4 * np.exp(-0.5 * t) * (1.2 + np.sin(3 * t)) - 0.05  # changes sign near the end


def test_constant_mean_gives_the_closed_form_fractional_pi():
    # I^gamma of a constant c is c t^gamma / Gamma(1 + gamma), which the trapezoid rule
    # integrates exactly: u_s(t) = -hpr c - hir c t^gamma / Gamma(1 + gamma)
    hpr, hir, gamma, c = 10.0, 15.0, 0.7, 0.3
    law = SprayLaw(SprayGains(hpr=hpr, hir=hir, gamma=gamma), DT)
    rates = np.array([_rate(law, c) for _ in range(200)])
    t = DT * np.arange(200)
    expected = -hpr * c - hir * c * t**gamma / math.gamma(1 + gamma)
    np.testing.assert_allclose(rates, expected, rtol=1e-12)
    assert float(law.sprayed[0]) == pytest.approx(-np.sum(rates) * DT, rel=1e-12)


def test_spray_is_the_law_clipped_at_zero_never_positive():
    law = SprayLaw(SprayGains(hpr=10.0, hir=15.0, gamma=0.7), DT)
    means = 0.4 * np.cos(2.0 * DT * np.arange(600))  # sign changes: the law turns positive
    rates, raw = [], []
    for m in means:
        rates.append(_rate(law, m))
        raw.append(-10.0 * m - 15.0 * float(law.integral[0]))  # eq. (26) before clipping
    assert np.all(np.array(rates) <= 0.0)
    assert np.sum(np.array(raw) > 0.0) > 100
    np.testing.assert_array_equal(rates, np.minimum(raw, 0.0))


def test_integer_pi_spray_matches_running_trapezoid_sum_to_round_off():
    hpr, hir = 10.0, 15.0
    means = _means(500)
    law = SprayLaw(SprayGains(hpr=hpr, hir=hir, gamma=1.0), DT)
    integral = 0.0
    for k, m in enumerate(means):
        if k:
            integral += DT * (means[k - 1] + m) / 2
        assert _rate(law, m) == pytest.approx(min(-hpr * m - hir * integral, 0.0), abs=1e-13)


def test_zero_integral_gain_is_the_pure_proportional_spray():
    means = _means(300)
    law = SprayLaw(SprayGains(hpr=7.0, hir=0.0, gamma=0.5), DT)
    rates = np.array([_rate(law, m) for m in means])
    np.testing.assert_array_equal(rates, np.minimum(-7.0 * means, 0.0))


def test_capacity_is_spent_exactly_then_spray_stops():
    # rate -5 spends 0.05 per step: two full steps, the third cut to the 0.023 left
    capacity = 0.123
    law = SprayLaw(SprayGains(hpr=10.0, hir=0.0, capacity=capacity), DT)
    rates = [_rate(law, 0.5) for _ in range(6)]
    assert rates[:2] == [-5.0, -5.0]
    assert rates[2] == pytest.approx(-2.3, rel=1e-12)
    assert rates[3:] == [0.0, 0.0, 0.0]
    assert float(law.sprayed[0]) == capacity
    assert float(law.remaining[0]) == 0.0
    assert -sum(rates) * DT == pytest.approx(capacity, rel=1e-14)


def test_zero_capacity_never_sprays():
    law = SprayLaw(SprayGains(capacity=0.0), DT)
    assert [_rate(law, 1.0) for _ in range(3)] == [0.0, 0.0, 0.0]
    assert float(law.sprayed[0]) == 0.0


def test_robot_capacity_total_is_exact_over_a_long_run(drive: Drive):
    capacity = 1.7
    params = RobotParams(spray=SprayGains(capacity=capacity), t_on=0.5)
    robot = Robot(params, DT, (0.5, 0.5))
    run = drive(robot, 300, (0.5, 0.5), mean=0.8)
    assert robot.sprayed == capacity
    spent = np.cumsum(-run["spray"] * DT)
    first_zero = int(np.argmax(spent >= capacity * (1 - 1e-12)))
    assert np.all(run["spray"][first_zero + 1 :] == 0.0)
    assert spent[-1] == pytest.approx(capacity, rel=1e-13)
