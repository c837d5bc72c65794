"""Tempered Caputo derivative by the L1 scheme: closed forms, orders, the implicit protocol."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import CaputoL1, ExactHistory, SOEHistory, make_caputo
from scipy.special import gamma, gammainc

HALVINGS = (100, 200, 400, 800)


def caputo_at_one(alpha: float, lam: float, power: float, steps: int) -> float:
    """L1 value at t = 1 of the tempered derivative of e^{-lam t} t^power."""
    dt = 1.0 / steps
    operator = CaputoL1(alpha, dt, lam)
    for k in range(steps + 1):
        t = k * dt
        value = operator.update(np.exp(-lam * t) * t**power)
    return float(value)


def reference_at_one(alpha: float, lam: float, power: float) -> float:
    """e^{-lam t} Gamma(p+1)/Gamma(p+1-alpha) t^{p-alpha} at t = 1."""
    return float(np.exp(-lam) * gamma(power + 1.0) / gamma(power + 1.0 - alpha))


@pytest.mark.parametrize("lam", [0.0, 1.0])
def test_l1_is_exact_for_linear_data(lam: float) -> None:
    for steps in (10, 100):
        value = caputo_at_one(0.7, lam, 1.0, steps)
        assert value == pytest.approx(reference_at_one(0.7, lam, 1.0), rel=1e-12)


@pytest.mark.parametrize(("alpha", "lam"), [(0.3, 0.0), (0.7, 0.0), (0.7, 1.0), (0.5, 2.0)])
def test_l1_converges_with_order_two_minus_alpha_for_smooth_data(
    alpha: float, lam: float, observed_orders
) -> None:
    errors = [
        abs(caputo_at_one(alpha, lam, 2.0, n) - reference_at_one(alpha, lam, 2.0)) for n in HALVINGS
    ]
    assert errors[-1] < 1e-3
    np.testing.assert_allclose(observed_orders(errors), 2.0 - alpha, atol=0.25)


@pytest.mark.parametrize(("alpha", "power"), [(0.7, 1.5), (0.3, 0.3), (0.5, 0.2), (0.5, 0.5)])
def test_l1_order_at_fixed_time_is_min_of_two_minus_alpha_and_one_plus_power(
    alpha: float, power: float, observed_orders
) -> None:
    # observed at t = 1 for f = t^power (non-smooth at 0 when power < 1): min(2 - alpha, 1 + power)
    errors = [
        abs(caputo_at_one(alpha, 0.0, power, n) - reference_at_one(alpha, 0.0, power))
        for n in HALVINGS
    ]
    np.testing.assert_allclose(observed_orders(errors), min(2.0 - alpha, 1.0 + power), atol=0.25)


def test_tempered_derivative_of_constant_converges_to_closed_form_up_to_t_1000(
    observed_orders,
) -> None:
    # e^{-lam t} D^alpha e^{lam t} = lam^alpha P(1 - alpha, lam t), and e^{lam t} would
    # overflow beyond t = 709: the folded weights must stay finite and keep order 2 - alpha
    alpha, lam, t_end = 0.7, 1.0, 1000.0
    errors = []
    for dt in (0.2, 0.1, 0.05):
        operator = CaputoL1(alpha, dt, lam)
        steps = round(t_end / dt)
        values = np.array([operator.update(1.0) for _ in range(steps + 1)])
        reference = lam**alpha * gammainc(1.0 - alpha, lam * dt * np.arange(steps + 1))
        assert np.all(np.isfinite(values))
        errors.append(float(np.max(np.abs(values - reference))))
    assert errors[-1] < 1e-2
    np.testing.assert_allclose(observed_orders(errors), 2.0 - alpha, atol=0.25)


def test_exponential_decay_has_zero_tempered_derivative() -> None:
    # D^{alpha,lam} (M0 e^{-lam t}) = 0: the amount law of the zero-flux PDE
    dt, lam = 0.01, 1.0
    operator = CaputoL1(0.7, dt, lam)
    values = [operator.update(3.0 * np.exp(-lam * k * dt)) for k in range(500)]
    assert np.max(np.abs(values)) < 1e-12


def test_update_returns_c0_times_sample_minus_memory() -> None:
    operator = CaputoL1(0.6, 0.02, 0.5, shape=(3,))
    rng = np.random.default_rng(4)
    operator.update(rng.normal(size=3))
    for _ in range(30):
        sample = rng.normal(size=3)
        expected = operator.c0 * sample - operator.memory()
        np.testing.assert_array_equal(operator.update(sample), expected)
    assert operator.c0 == pytest.approx(0.02**-0.6 / gamma(1.4), rel=1e-15)
    assert operator.step == 30


def test_first_update_sets_initial_value_and_returns_zero() -> None:
    operator = CaputoL1(0.7, 0.1, shape=(2,))
    np.testing.assert_array_equal(operator.update([5.0, -1.0]), [0.0, 0.0])
    # memory() now holds c0 f_0: a constant continuation has zero derivative
    np.testing.assert_allclose(operator.memory(), operator.c0 * np.array([5.0, -1.0]))
    np.testing.assert_allclose(operator.update([5.0, -1.0]), 0.0, atol=1e-12)


def test_arrays_give_the_elementwise_scalar_results_exactly() -> None:
    rng = np.random.default_rng(7)
    series = rng.normal(size=(40, 31, 31))
    field = CaputoL1(0.7, 0.004, 1.0, shape=(31, 31))
    scalars = [CaputoL1(0.7, 0.004, 1.0) for _ in range(3)]
    picks = [(0, 0), (12, 30), (30, 5)]
    for sample in series:
        out = field.update(sample)
        for operator, (i, j) in zip(scalars, picks, strict=True):
            assert operator.update(sample[i, j]) == out[i, j]


@pytest.mark.parametrize("history", [ExactHistory(), SOEHistory()])
def test_make_caputo_of_the_l1_history_modes_commits_as_caputo_l1_updates(history):
    derivative = make_caputo(0.7, 0.01, 1.0, (3,), history)
    reference = CaputoL1(0.7, 0.01, 1.0, shape=(3,), history=history)
    assert derivative.c0 == reference.c0
    samples = np.random.default_rng(5).random((20, 3))
    reference.update(samples[0])
    derivative.commit(samples[0].copy())
    for sample in samples[1:]:
        np.testing.assert_array_equal(derivative.memory(), reference.memory())
        reference.update(sample)
        derivative.commit(sample.copy())


def test_make_caputo_refuses_an_unknown_history_mode():
    with pytest.raises(ParameterError, match=r"history = 'fast' is not a history mode"):
        make_caputo(0.7, 0.01, 1.0, (3,), "fast")  # type: ignore[arg-type]
