"""StackedRLIntegral: several RL integrals in one pass, each bit for bit its own RLIntegral."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import (
    ExactHistory,
    IntegralSpec,
    OustaloupHistory,
    SOEHistory,
    make_integral,
)
from fodiff_core.fractional.stacked import StackedRLIntegral, stackable
from fodiff_core.fractional.weights import TrapezoidWeights

DT = 0.004
STEPS = 400  # past six flushes of the subnormal-bound states (every 64 pushes)


def _signals(shapes: list[tuple[int, ...]], seed: int) -> list[np.ndarray]:
    """Per signal, ``STEPS`` samples: random for 40 steps, then held at the first sample.

    Held at ``f_0``, the integrand ``f - f_0`` is 0 and the exponential states decay into
    the range the flush sets to 0.
    """
    rng = np.random.default_rng(seed)
    signals = []
    for shape in shapes:
        samples = rng.normal(0.0, 1.0, (STEPS, *shape))
        samples[40:] = samples[0]
        signals.append(samples)
    return signals


@pytest.mark.parametrize("robots", [1, 2, 4, 9])
@pytest.mark.parametrize("orders", [(0.9, 0.7), (1.0, 0.5), (0.3, 1.0)])
@pytest.mark.parametrize("method", ["trapezoid", "grunwald"])
def test_each_signal_gets_the_bits_of_its_own_rl_integral(
    method: str, orders: tuple[float, float], robots: int
) -> None:
    specs = [IntegralSpec(order, method, SOEHistory(1e-9, 1e4)) for order in orders]
    shapes = [(robots, 2), (robots,)]
    alone = [make_integral(spec, DT, shape) for spec, shape in zip(specs, shapes, strict=True)]
    stacked = StackedRLIntegral(specs, DT, shapes)
    signals = _signals(shapes, seed=robots)
    assert all(
        np.array_equal(value, np.zeros(shape))
        for value, shape in zip(stacked.values, shapes, strict=True)
    )
    for k in range(STEPS):
        samples = [signal[k] for signal in signals]
        expected = [each.advance(sample) for each, sample in zip(alone, samples, strict=True)]
        got = stacked.advance(samples)
        for want, value in zip(expected, got, strict=True):
            assert value.shape == want.shape
            assert np.array_equal(value, want)
            assert not value.flags.writeable
        assert all(np.array_equal(a, b) for a, b in zip(stacked.values, got, strict=True))
        # the states too (a flush missed would change the values below their round-off)
        for each, states in zip(alone, _states_of(stacked), strict=True):
            assert np.array_equal(states, _rows_of(each))


def _rows_of(integral: object) -> np.ndarray:
    """An RLIntegral's SOE rows (states, then the exact window), one column an entry."""
    convolution = integral._convolution  # type: ignore[attr-defined]
    return convolution._rows[:, : convolution._size]


def _states_of(stacked: StackedRLIntegral) -> list[np.ndarray]:
    """The stacked rows of each signal, without the rows of weight 0 before its tail."""
    rows = stacked._rows
    return [
        rows[stacked._terms - np.count_nonzero(stacked._ratios[:, columns.start]) :, columns]
        for columns in stacked._columns
    ]


def test_the_shortest_t_max_refuses_the_run_at_the_step_its_own_integral_does() -> None:
    specs = [
        IntegralSpec(0.9, history=SOEHistory(1e-9, 1.0)),
        IntegralSpec(0.7, history=SOEHistory(1e-9, 0.1)),
    ]
    alone = make_integral(specs[1], DT, (3,))
    stacked = StackedRLIntegral(specs, DT, [(3,), (3,)])
    sample = np.full(3, 0.5)
    # lags up to max_lag are covered: the first sample, then max_lag + 1 pushes
    steps = TrapezoidWeights(0.7, DT).tail(1e-9, 0.1).max_lag + 2
    for _ in range(steps):
        alone.advance(sample)
        stacked.advance([sample, sample])
    with pytest.raises(ParameterError, match=r"SOEHistory.t_max = 0.1 is too short"):
        alone.advance(sample)
    with pytest.raises(ParameterError, match=r"SOEHistory.t_max = 0.1 is too short"):
        stacked.advance([sample, sample])


@pytest.mark.parametrize(
    "specs",
    [
        [IntegralSpec(0.9, history=ExactHistory()), IntegralSpec(0.7, history=SOEHistory())],
        [
            IntegralSpec(0.9, "oustaloup", OustaloupHistory((1e-3, 500.0), 11)),
            IntegralSpec(0.7, history=SOEHistory()),
        ],
        # the trapezoid keeps lag 1 exact, Grünwald only lag 0: not one window
        [IntegralSpec(0.9, history=SOEHistory()), IntegralSpec(0.7, "grunwald", SOEHistory())],
    ],
    ids=["exact", "oustaloup", "two-windows"],
)
def test_integrals_it_cannot_stack_are_refused(specs: list[IntegralSpec]) -> None:
    assert not stackable(specs, DT)
    with pytest.raises(ParameterError, match="each a quadrature with an SOEHistory"):
        StackedRLIntegral(specs, DT, [(2,), (1,)])


def test_one_shape_a_spec_is_required() -> None:
    specs = [IntegralSpec(0.9, history=SOEHistory())]
    assert stackable(specs, DT)
    with pytest.raises(ParameterError, match="one a shape"):
        StackedRLIntegral(specs, DT, [(2,), (1,)])
