"""Riemann-Liouville integral (eq. 3): closed forms, orders, beta = 1, arrays."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.fractional import IntegralSpec, make_integral
from scipy.integrate import cumulative_trapezoid
from scipy.special import gamma

HALVINGS = (50, 100, 200, 400)


def integral_at_one(order: float, method: str, power: float, steps: int) -> float:
    """I^order of 1 + t^power at t = 1 (the constant checks the f_0 handling too)."""
    dt = 1.0 / steps
    operator = make_integral(IntegralSpec(order, method), dt)
    for k in range(steps + 1):
        value = operator.update(1.0 + (k * dt) ** power)
    return float(value)


def reference_at_one(order: float, power: float) -> float:
    """1/Gamma(1+b) + Gamma(p+1)/Gamma(p+1+b) at t = 1."""
    return float(1.0 / gamma(1.0 + order) + gamma(power + 1.0) / gamma(power + 1.0 + order))


@pytest.mark.parametrize("order", [0.3, 0.7, 1.0])
@pytest.mark.parametrize("steps", [7, 5000])
def test_trapezoid_is_exact_for_linear_data(order: float, steps: int) -> None:
    # 5000 steps exercise the series form of the weights at large lags
    assert integral_at_one(order, "trapezoid", 1.0, steps) == pytest.approx(
        reference_at_one(order, 1.0), rel=1e-12
    )


@pytest.mark.parametrize("order", [0.3, 0.5, 0.9, 1.0])
def test_trapezoid_converges_with_order_two_for_smooth_data(order: float, observed_orders) -> None:
    errors = [
        abs(integral_at_one(order, "trapezoid", 2.0, n) - reference_at_one(order, 2.0))
        for n in HALVINGS
    ]
    assert errors[-1] < 1e-5
    np.testing.assert_allclose(observed_orders(errors), 2.0, atol=0.25)


@pytest.mark.parametrize("order", [0.3, 0.5, 0.9, 1.0])
def test_grunwald_converges_with_order_one(order: float, observed_orders) -> None:
    errors = [
        abs(integral_at_one(order, "grunwald", 2.0, n) - reference_at_one(order, 2.0))
        for n in HALVINGS
    ]
    assert errors[-1] < 1e-2
    np.testing.assert_allclose(observed_orders(errors), 1.0, atol=0.25)


@pytest.mark.parametrize("method", ["trapezoid", "grunwald"])
def test_constant_is_integrated_exactly(method: str) -> None:
    operator = make_integral(IntegralSpec(0.6, method), 0.1)
    values = [operator.update(2.5) for _ in range(50)]
    t = 0.1 * np.arange(50)
    np.testing.assert_allclose(values, 2.5 * t**0.6 / gamma(1.6), rtol=1e-12, atol=0.0)


def test_order_one_trapezoid_is_the_cumulative_trapezoid_rule() -> None:
    dt = 0.01
    t = dt * np.arange(2000)
    signal = np.sin(3.0 * t) + 0.5 * t
    operator = make_integral(IntegralSpec(1.0, "trapezoid"), dt)
    values = np.array([operator.update(x) for x in signal])
    np.testing.assert_allclose(
        values, cumulative_trapezoid(signal, dx=dt, initial=0.0), rtol=0.0, atol=1e-12
    )


def test_order_one_grunwald_is_the_backward_rectangle_sum() -> None:
    dt = 0.01
    signal = np.cos(np.arange(2000) * dt)
    operator = make_integral(IntegralSpec(1.0, "grunwald"), dt)
    values = np.array([operator.update(x) for x in signal])
    expected = np.concatenate(([0.0], dt * np.cumsum(signal[1:])))
    np.testing.assert_allclose(values, expected, rtol=0.0, atol=1e-12)


def test_first_sample_returns_zero_and_value_tracks_the_last_result() -> None:
    operator = make_integral(IntegralSpec(0.5), 0.1, shape=(2,))
    np.testing.assert_array_equal(operator.value, [0.0, 0.0])
    np.testing.assert_array_equal(operator.update([3.0, 4.0]), [0.0, 0.0])
    second = operator.update([3.0, 4.0])
    np.testing.assert_allclose(second, np.array([3.0, 4.0]) * 0.1**0.5 / gamma(1.5))
    np.testing.assert_array_equal(operator.value, second)
    assert operator.step == 1


@pytest.mark.parametrize("method", ["trapezoid", "grunwald"])
@pytest.mark.parametrize("shape", [(2,), (31, 31)])
def test_arrays_give_the_elementwise_scalar_results_exactly(
    method: str, shape: tuple[int, ...]
) -> None:
    rng = np.random.default_rng(11)
    series = rng.normal(size=(60, *shape))
    spec = IntegralSpec(0.7, method)
    field = make_integral(spec, 0.05, shape)
    index = tuple(size - 1 for size in shape)
    scalar = make_integral(spec, 0.05)
    for sample in series:
        assert scalar.update(sample[index]) == field.update(sample)[index]
