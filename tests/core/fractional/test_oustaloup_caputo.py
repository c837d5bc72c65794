"""The tempered Caputo derivative by Oustaloup's filter (field.history: oustaloup): its modes,
its direct term, and convergence to the L1 scheme as the band widens and the order grows."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from fodiff_core.errors import FodiffError
from fodiff_core.fractional import (
    CaputoL1,
    OustaloupCaputo,
    OustaloupHistory,
    make_caputo,
    oustaloup_modes,
    oustaloup_zpk,
)
from scipy.special import gamma

DT = 0.004
CASES = [(0.7, 1.0), (0.3, 0.0), (0.5, 2.0)]


def _distance_to_l1(alpha: float, lam: float, history: OustaloupHistory) -> float:
    """max |D_oustaloup f - D_L1 f| / max |D_L1 f| over t_1..t_500 for f = e^{-lam t}(1 + t^2)."""
    t = DT * np.arange(501)
    samples = np.exp(-lam * t) * (1 + t**2)
    filtered, l1 = make_caputo(alpha, DT, lam, history=history), CaputoL1(alpha, DT, lam)
    ours = np.array([float(filtered.update(value)) for value in samples])[1:]
    reference = np.array([float(l1.update(value)) for value in samples])[1:]
    return float(np.max(np.abs(ours - reference)) / np.max(np.abs(reference)))


def _slope(x: list[float], y: list[float]) -> float:
    return float(np.polyfit(x, np.log(y), 1)[0])


@pytest.mark.parametrize(("alpha", "lam"), CASES)
def test_widening_the_band_converges_to_the_l1_scheme_with_order_one(alpha, lam) -> None:
    # band [1/R, R] at 4 pairs per decade: the kernel differs from t^-alpha/Gamma(1-alpha) by
    # O(1/R) at both edges, and the modes are integrated as L1 interpolates
    widths = [10**3.5, 10**4.0, 10**4.5, 10**5.0, 10**5.5]
    distances = [
        _distance_to_l1(alpha, lam, OustaloupHistory((1 / r, r), round(8 * math.log10(r))))
        for r in widths
    ]
    assert distances[-1] < 1e-5
    order = -_slope([math.log(r) for r in widths], distances)
    assert order == pytest.approx(1.0, abs=0.25)


@pytest.mark.parametrize(("alpha", "lam"), CASES)
def test_more_pairs_approach_the_l1_scheme_geometrically(alpha, lam) -> None:
    # fixed band [1e-5, 1e5] (r = 1e10): the rate per pair lies between the half and the
    # whole of the trapezoid rule's 2 pi^2 / ln r on the log-frequency grid
    orders = [4, 6, 8, 10, 12, 14]
    distances = [_distance_to_l1(alpha, lam, OustaloupHistory((1e-5, 1e5), n)) for n in orders]
    assert all(later < earlier for earlier, later in itertools.pairwise(distances))
    rate = -_slope([float(n) for n in orders], distances)
    full = 2 * math.pi**2 / math.log(1e10)
    assert full / 2 < rate < full


def test_the_modes_are_the_partial_fractions_of_oustaloups_product() -> None:
    history = OustaloupHistory((1e-4, 1e4), 30)
    zeros, poles, gain = oustaloup_zpk(0.7, history.band, history.order)
    k, coefficients, rates = oustaloup_modes(0.7, history)
    s = np.array([1e-3, 0.3, 1.0, 40.0, 2e3]) * 1j
    product = gain * np.prod((s[:, None] + zeros) / (s[:, None] + poles), axis=1)
    fractions = k + np.sum(coefficients / (s[:, None] + rates), axis=1)
    np.testing.assert_allclose(fractions, product, rtol=1e-10)
    assert k == gain
    assert np.array_equal(rates, poles)
    assert (coefficients < 0).all()  # interlaced zeros and poles


@pytest.mark.parametrize(
    "history", [OustaloupHistory((1e-3, 1e3), 11), OustaloupHistory((1.0, 2.0), 1)]
)
def test_the_direct_term_is_the_step_responses_mean_over_the_first_step(history) -> None:
    k, coefficients, rates = oustaloup_modes(0.7, history)
    sigma = np.linspace(0.0, DT, 200_001)
    response = k + np.sum(
        (coefficients / rates)[:, None] * -np.expm1(-rates[:, None] * sigma), axis=0
    )
    mean = float(np.mean((response[1:] + response[:-1]) / 2))
    derivative = OustaloupCaputo(0.7, DT, 1.0, (), history)
    assert derivative.c0 == pytest.approx(mean, rel=1e-8)
    assert derivative.c0 > 0.0  # the step response is at least G(0) = w_b^alpha


def test_a_wide_band_has_the_l1_weight_as_its_direct_term() -> None:
    derivative = OustaloupCaputo(0.7, DT, 1.0, (), OustaloupHistory((1e-8, 1e8), 60))
    assert derivative.c0 == pytest.approx(DT**-0.7 / gamma(1.3), rel=1e-5)


def test_the_tempered_derivative_of_e_minus_lam_t_is_zero() -> None:
    derivative = OustaloupCaputo(0.6, DT, 1.5, (), OustaloupHistory((1e-3, 1e3), 11))
    values = [derivative.update(3.0 * math.exp(-1.5 * k * DT)) for k in range(200)]
    assert np.max(np.abs(values)) < 1e-12


def test_arrays_give_the_elementwise_scalar_results_exactly() -> None:
    history = OustaloupHistory((1e-3, 1e3), 11)
    rng = np.random.default_rng(2)
    series = rng.normal(size=(80, 7, 5))
    field = OustaloupCaputo(0.7, DT, 1.0, (7, 5), history)
    scalar = OustaloupCaputo(0.7, DT, 1.0, (), history)
    for sample in series:
        assert scalar.update(sample[3, 2]) == field.update(sample)[3, 2]
        assert scalar.memory() == field.memory()[3, 2]
    assert field.step == 79


def test_memory_before_the_initial_value_is_an_error() -> None:
    derivative = OustaloupCaputo(0.7, DT, 1.0, (3,), OustaloupHistory())
    with pytest.raises(FodiffError, match=r"needs the initial value"):
        derivative.memory()


def test_make_caputo_keeps_the_l1_scheme_for_the_other_histories() -> None:
    assert isinstance(make_caputo(0.7, DT, 1.0), CaputoL1)
    assert isinstance(make_caputo(0.7, DT, 1.0, history=OustaloupHistory()), OustaloupCaputo)
