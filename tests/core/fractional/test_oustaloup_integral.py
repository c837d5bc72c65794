"""The RL integral by Oustaloup's filter (control.integral_method: oustaloup): convergence to
the exact I^beta t as the band widens and the order grows, rows, and validation."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import (
    ExactHistory,
    IntegralSpec,
    OustaloupHistory,
    OustaloupIntegral,
    make_integral,
    oustaloup_zpk,
)
from scipy.special import gamma

DT = 1e-3
T = 2.0


def _error(beta: float, band: tuple[float, float], order: int) -> float:
    """max |I f / I^beta f - 1| over [T/4, T] for f = t, I^beta t = t^{1+beta}/Gamma(2+beta)."""
    integral = make_integral(IntegralSpec(beta, "oustaloup", OustaloupHistory(band, order)), DT)
    t = DT * np.arange(round(T / DT) + 1)
    values = np.array([float(integral.update(value)) for value in t])
    later = t >= T / 4
    exact = t[later] ** (1 + beta) / gamma(2 + beta)
    return float(np.max(np.abs(values[later] / exact - 1.0)))


def _slope(x: list[float], y: list[float]) -> float:
    """The least-squares slope of log y against x."""
    return float(np.polyfit(x, np.log(y), 1)[0])


@pytest.mark.parametrize("beta", [0.5, 0.9])
def test_widening_the_band_converges_with_order_one_in_its_width(beta: float) -> None:
    # band [1/R, R] at 3 pairs per decade: each edge's relative error is O(1/R) (the edge
    # pairs' s/w_h and w_b/s terms), whatever beta
    widths = [10**1.5, 10**2.0, 10**2.5, 10**3.0]
    errors = [_error(beta, (1 / r, r), round(6 * math.log10(r))) for r in widths]
    assert errors[-1] < 4e-3
    order = -_slope([math.log(r) for r in widths], errors)
    assert order == pytest.approx(1.0, abs=0.25)


@pytest.mark.parametrize("beta", [0.5, 0.9])
def test_more_pairs_shrink_the_ripple_geometrically(beta: float) -> None:
    # on a fixed band [1e-3, 1e3] (r = 1e6) the error falls by a constant factor per pair,
    # at a rate between the half and the whole of the trapezoid rule's 2 pi^2 / ln r on the
    # log-frequency grid (the kernel is analytic in a strip of half-width pi)
    orders = [2, 3, 4, 5, 6]
    errors = [_error(beta, (1e-3, 1e3), order) for order in orders]
    assert all(later < earlier for earlier, later in itertools.pairwise(errors))
    rate = -_slope([float(order) for order in orders], errors)
    full = 2 * math.pi**2 / math.log(1e6)
    assert full / 2 < rate < full


def test_rows_give_each_robot_alone_bit_for_bit() -> None:
    spec = IntegralSpec(0.7, "oustaloup", OustaloupHistory((1e-3, 5e2), 11))
    rng = np.random.default_rng(5)
    series = rng.normal(size=(300, 4, 2))
    batch = make_integral(spec, 0.004, shape=(4, 2))
    alone = [make_integral(spec, 0.004, shape=(1, 2)) for _ in range(4)]
    for sample in series:
        rows = batch.advance(sample)
        for robot, integral in enumerate(alone):
            single = integral.advance(sample[robot : robot + 1])
            assert np.array_equal(single[0], rows[robot])
    assert isinstance(batch, OustaloupIntegral)
    assert batch.step == 299
    assert not batch.advance(series[0]).flags.writeable


def test_its_first_value_is_the_filters_direct_term_not_zero() -> None:
    history = OustaloupHistory((1e-3, 5e2), 11)
    integral = make_integral(IntegralSpec(0.7, "oustaloup", history), 0.004)
    zeros, poles, gain = oustaloup_zpk(-0.7, history.band, history.order)
    direct = gain * np.prod((2 / 0.004 + zeros) / (2 / 0.004 + poles))  # Tustin: G(2/dt)
    assert float(integral.update(2.0)) == pytest.approx(2.0 * direct, rel=1e-9)
    assert float(make_integral(IntegralSpec(0.7), 0.004).update(2.0)) == 0.0


@pytest.mark.parametrize(
    ("arguments", "match"),
    [
        ({"order": 1.0}, r"IntegralSpec\.order = 1\.0 is outside the allowed range \(0\.0, 1\.0\)"),
        ({"history": ExactHistory()}, r"is not one of OustaloupHistory\(\.\.\.\) \(method 'oust"),
        ({"method": "trapezoid"}, r"is not one of ExactHistory\(\), SOEHistory\(\.\.\.\)"),
        ({"method": "crone"}, r"'trapezoid', 'oustaloup'"),
    ],
)
def test_a_bad_spec_is_refused_naming_the_field(arguments: dict, match: str) -> None:
    given = {"order": 0.7, "method": "oustaloup", "history": OustaloupHistory()} | arguments
    with pytest.raises(ParameterError, match=match):
        IntegralSpec(**given)


def test_a_band_reaching_nyquist_is_refused() -> None:
    spec = IntegralSpec(0.7, "oustaloup", OustaloupHistory((1e-3, 1e3), 11))
    with pytest.raises(ParameterError, match=r"band\[1\] = 1000\.0 .*\(0\.001, 785\.39"):
        make_integral(spec, 0.004)


@pytest.mark.parametrize(
    ("arguments", "match"),
    [
        ({"band": (1.0, 0.5)}, r"OustaloupHistory\.band\[1\] = 0\.5 .*\(1\.0, inf\)"),
        ({"band": (0.0, 1.0)}, r"OustaloupHistory\.band\[0\] = 0\.0 .*\(0\.0, inf\)"),
        ({"band": (1.0,)}, r"OustaloupHistory\.band = \(1\.0,\) is not a pair"),
        ({"order": 61}, r"OustaloupHistory\.order = 61 .*\[1, 60\]"),
    ],
)
def test_a_bad_oustaloup_history_is_refused(arguments: dict, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        OustaloupHistory(**arguments)
