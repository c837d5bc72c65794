"""Sum-of-exponentials kernels: relative error on the window, size, exact special cases."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from fodiff_core.fractional import ExponentialSum, grunwald_soe, power_law_soe
from fodiff_core.fractional import soe as soe_fit
from fodiff_core.fractional.soe import grunwald_weights
from numpy.typing import NDArray


@pytest.mark.parametrize("exponent", [0.7, 0.5, 0.3, 0.1, 0.01])
@pytest.mark.parametrize("tolerance", [1e-6, 1e-9, 1e-12])
def test_power_law_soe_meets_the_relative_tolerance_on_the_window(
    exponent: float, tolerance: float
) -> None:
    t_min, t_max = 0.004, 1e4
    soe = power_law_soe(exponent, t_min, t_max, tolerance)
    t = np.geomspace(t_min, t_max, 50_001)  # denser than, and offset from, the fit's grid
    error = np.max(np.abs(soe(t) * t**exponent - 1.0))
    assert error <= tolerance
    assert np.all(soe.rates >= 0.0)
    assert np.all(soe.weights > 0.0)


def test_power_law_soe_stays_small_over_six_decades() -> None:
    # the point of the fast history: a few dozen exponentials replace 2.5 million samples
    assert len(power_law_soe(0.7, 0.004, 1e4, 1e-9)) <= 60
    assert len(power_law_soe(0.7, 0.004, 1e4, 1e-6)) < len(power_law_soe(0.7, 0.004, 1e4, 1e-12))


@pytest.mark.parametrize("order", [0.3, 0.5, 0.9])
@pytest.mark.parametrize(("tolerance", "lags"), [(1e-9, 100_000), (1e-12, 2_000)])
def test_grunwald_soe_matches_the_weights_at_every_lag(
    order: float, tolerance: float, lags: int
) -> None:
    # the reference (a running product) is itself good to ~m * 1e-16: few lags at 1e-12
    soe = grunwald_soe(order, 1.0, float(lags), tolerance)
    exact = grunwald_weights(order, lags + 1)[1:]
    error = np.max(np.abs(soe(np.arange(1.0, lags + 1)) / exact - 1.0))
    assert error <= tolerance


FITS = [
    (soe_fit._power_law_soe, 0.7, 0.004, 6.0, 1e-9),  # the field's kernel of the static preset
    (soe_fit._power_law_soe, 0.1, 0.004, 24.0, 1e-9),  # a FOPI integral's
    (soe_fit._power_law_soe, 0.3, 0.004, 1e4, 1e-12),
    (soe_fit._power_law_soe, 0.5, 0.004, 600.0, 1e-6),
    (soe_fit._grunwald_soe, 0.9, 1.0, 1500.0, 1e-9),
    (soe_fit._grunwald_soe, 0.3, 1.0, 1e5, 1e-12),
]


@pytest.mark.parametrize(("fit", "window"), [(fit, window) for fit, *window in FITS])
def test_the_coarse_check_of_a_candidate_changes_no_bit_of_the_fit(
    monkeypatch: pytest.MonkeyPatch, fit: Any, window: list[float]
) -> None:
    # every 16th grid point refutes most candidates early; a coarse error of 0 refutes none,
    # and the whole grid decides every candidate, as the fit did before the coarse check
    def fitted() -> ExponentialSum:
        result: ExponentialSum = fit.__wrapped__(*window)  # past the cache
        return result

    coarse = fitted()
    relative_error = soe_fit._relative_error

    def whole_grid_only(soe: ExponentialSum, times: NDArray[np.float64], exact: Any) -> float:
        return relative_error(soe, times, exact) if times.size == soe_fit._GRID_POINTS else 0.0

    monkeypatch.setattr(soe_fit, "_relative_error", whole_grid_only)
    whole = fitted()
    assert np.array_equal(coarse.rates, whole.rates)
    assert np.array_equal(coarse.weights, whole.weights)


def test_order_one_kernels_are_one_exact_exponential() -> None:
    for soe in (power_law_soe(0.0, 0.01, 10.0, 1e-9), grunwald_soe(1.0, 1.0, 10.0, 1e-9)):
        assert len(soe) == 1
        np.testing.assert_array_equal(soe(np.array([0.01, 3.0, 10.0])), 1.0)


def test_grunwald_weights_are_the_binomial_series_of_one_minus_z_to_minus_beta() -> None:
    # (1 - z)^{-1/2} = 1 + z/2 + 3 z^2/8 + 5 z^3/16 + ...
    np.testing.assert_allclose(grunwald_weights(0.5, 4), [1.0, 0.5, 0.375, 0.3125], rtol=1e-15)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: power_law_soe(1.0, 0.1, 1.0, 1e-9), r"exponent = 1\.0 .*\[0\.0, 1\.0\)"),
        (lambda: power_law_soe(0.5, 0.0, 1.0, 1e-9), r"t_min = 0\.0 .*\(0\.0, inf\)"),
        (lambda: power_law_soe(0.5, 1.0, 0.5, 1e-9), r"t_max = 0\.5 .*\(1\.0, inf\)"),
        (lambda: grunwald_soe(0.5, 1.0, 9.0, 0.5), r"tolerance = 0\.5 .*\[1e-12, 0\.1\]"),
    ],
)
def test_soe_generators_reject_bad_windows(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()
