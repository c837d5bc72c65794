"""The fast (sum-of-exponentials) history gives the exact-history results within tolerance."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import CaputoL1, ExactHistory, IntegralSpec, SOEHistory, make_integral
from fodiff_core.fractional.weights import L1Weights

STEPS = 10_000
DT = 0.01


def signal() -> np.ndarray:
    """Two channels over 10,001 samples: an offset sine and a decaying oscillation."""
    t = DT * np.arange(STEPS + 1)
    return np.stack([1.5 + np.sin(t), np.exp(-0.3 * t) * np.cos(3.0 * t)], axis=1)


def run(operator, samples: np.ndarray) -> np.ndarray:
    return np.array([operator.update(sample) for sample in samples])


@pytest.mark.parametrize(("lam", "tolerance"), [(0.0, 1e-6), (1.0, 1e-6), (0.0, 1e-9)])
def test_soe_caputo_matches_exact_over_ten_thousand_steps(lam: float, tolerance: float) -> None:
    samples = signal()
    exact = run(CaputoL1(0.7, DT, lam, (2,), ExactHistory()), samples)
    fast = run(
        CaputoL1(0.7, DT, lam, (2,), SOEHistory(tolerance, t_max=STEPS * DT * 1.01)), samples
    )
    error = np.max(np.abs(fast - exact))
    assert error <= tolerance * np.max(np.abs(exact))
    assert error > 0.0  # the two histories are really different computations


@pytest.mark.parametrize("method", ["trapezoid", "grunwald"])
@pytest.mark.parametrize("order", [0.3, 0.7, 1.0])
def test_soe_integral_matches_exact_over_ten_thousand_steps(method: str, order: float) -> None:
    tolerance = 1e-6
    samples = signal()
    exact = run(make_integral(IntegralSpec(order, method), DT, (2,)), samples)
    soe = SOEHistory(tolerance, t_max=STEPS * DT * 1.01)
    fast = run(make_integral(IntegralSpec(order, method, soe), DT, (2,)), samples)
    assert np.max(np.abs(fast - exact)) <= tolerance * np.max(np.abs(exact))


def test_soe_caputo_keeps_the_exact_decay_law() -> None:
    # x_k = f_k - e^{-lam dt} f_{k-1} vanishes for f = e^{-lam t}: no SOE error at all
    operator = CaputoL1(0.7, 0.01, 1.0, (3, 3), SOEHistory(1e-6, t_max=100.0))
    values = [operator.update(np.full((3, 3), np.exp(-0.01 * k))) for k in range(2000)]
    assert np.max(np.abs(values)) < 1e-12


def test_soe_history_runs_up_to_t_max_and_refuses_to_go_past_it() -> None:
    operator = CaputoL1(0.5, 0.1, history=SOEHistory(1e-6, t_max=1.0))
    for _ in range(11):  # t_0 .. t_10 = t_max
        operator.update(1.0)
    assert operator.step * 0.1 == pytest.approx(1.0)
    with pytest.raises(ParameterError, match=r"SOEHistory\.t_max = 1\.0 is too short"):
        operator.update(1.0)


def test_history_modes_validate_their_parameters() -> None:
    with pytest.raises(ParameterError, match=r"SOEHistory\.tolerance = 0\.0 .*\[1e-12, 0\.1\]"):
        SOEHistory(tolerance=0.0)
    with pytest.raises(ParameterError, match=r"SOEHistory\.t_max = -1\.0 .*\(0\.0, inf\)"):
        SOEHistory(t_max=-1.0)
    with pytest.raises(ParameterError, match=r"history = 'fast' is not a history mode"):
        CaputoL1(0.5, 0.1, history="fast")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "build",
    [
        lambda shape: CaputoL1(0.7, 0.004, 1.0, shape, SOEHistory(1e-9, t_max=10.0)),
        lambda shape: make_integral(
            IntegralSpec(0.9, "trapezoid", SOEHistory(1e-9, t_max=10.0)), 0.004, shape
        ),
        lambda shape: make_integral(
            IntegralSpec(0.5, "grunwald", SOEHistory(1e-9, t_max=10.0)), 0.004, shape
        ),
    ],
    ids=["caputo", "trapezoid", "grunwald"],
)
def test_soe_arrays_give_the_elementwise_scalar_results_exactly(build) -> None:
    rng = np.random.default_rng(5)
    series = rng.normal(size=(80, 31, 31))
    field, scalar = build((31, 31)), build(())
    for sample in series:
        assert scalar.update(sample[30, 2]) == field.update(sample)[30, 2]


def test_soe_states_of_a_dying_signal_hold_no_subnormal_values() -> None:
    # a node clipped to zero for good: its SOE states decay through the subnormal range,
    # where arithmetic is many times slower, unless flushed
    operator = CaputoL1(0.7, 0.004, 1.0, (4,), SOEHistory(1e-9, t_max=1e4))
    tiny = np.finfo(np.float64).tiny
    for k in range(6000):
        operator.update(np.arange(4.0) if k < 10 else np.zeros(4))
    rows = operator._convolution._rows
    assert not np.any((rows != 0.0) & (np.abs(rows) < tiny))
    assert np.any(rows != 0.0)  # the flush keeps what is still representable


def test_the_tempered_l1_tail_fits_the_power_law_only_where_the_tempering_leaves_it_visible():
    # eq. (10)'s weights carry e^{-lam m dt}: past ln(8 / tol) / lam the exponentials need
    # not follow t^{-alpha}, so the tempered tail has fewer of them than the plain one
    tolerance, dt, lam = 1e-9, 0.004, 1.0
    weights = L1Weights(0.7, dt, lam)
    tail = weights.tail(tolerance, 1e4)
    assert tail.ratios.size < L1Weights(0.7, dt, 0.0).tail(tolerance, 1e4).ratios.size
    assert tail.max_lag == L1Weights(0.7, dt, 0.0).tail(tolerance, 1e4).max_lag  # same t_max
    count = 40_000  # 160 s, far past the horizon of 22.8 s
    exact = weights.exact(count)[1:]  # lags 1 .. count - 1 (lag 0 is exact)
    lags = np.arange(1, count)
    approximate = np.einsum("l,ml->m", tail.coefficients, tail.ratios ** (lags[:, None] - 1))
    error = np.abs(approximate - exact)
    horizon = int(np.log(8.0 / tolerance) / lam / dt)
    assert np.max(error[: horizon - 1] / exact[: horizon - 1]) <= tolerance
    untempered_at_horizon = exact[horizon - 1] * np.exp(lam * horizon * dt)
    assert np.max(error[horizon - 1 :]) <= tolerance / 8.0 * untempered_at_horizon
    assert np.sum(error) <= tolerance * np.sum(exact)
