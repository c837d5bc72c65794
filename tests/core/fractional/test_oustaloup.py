"""Oustaloup filter: frequency response and step response of s^nu, arrays, validation."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import OustaloupFilter
from scipy.special import gamma

BAND = (1e-3, 1e3)


@pytest.mark.parametrize("nu", [-0.9, -0.5, 0.3, 0.5])
def test_frequency_response_is_within_one_percent_of_j_omega_power_nu_inside_the_band(
    nu: float,
) -> None:
    # 12 pairs over 6 decades; the inner two decades are 2 decades from each edge
    omega = np.geomspace(1e-1, 1e1, 400)
    response = OustaloupFilter(nu, BAND, 12, 1e-4).frequency_response(omega)
    error = np.abs(response - (1j * omega) ** nu) / omega**nu
    assert np.max(error) < 1e-2


def test_more_pairs_reduce_the_ripple() -> None:
    omega = np.geomspace(1e-1, 1e1, 400)
    errors = [
        np.max(
            np.abs(
                OustaloupFilter(0.5, BAND, n, 1e-4).frequency_response(omega) - (1j * omega) ** 0.5
            )
            / omega**0.5
        )
        for n in (4, 8)
    ]
    assert errors[0] > 0.1 > 5 * errors[1]


@pytest.mark.parametrize("nu", [-0.9, -0.5, 0.3, 0.5])
def test_step_response_follows_t_power_minus_nu_over_gamma_in_the_middle_time_scales(
    nu: float,
) -> None:
    dt = 1e-3
    steps = 10_000
    operator = OustaloupFilter(nu, BAND, 12, dt)
    response = np.array([operator.update(1.0) for _ in range(steps + 1)])
    t = dt * np.arange(steps + 1)
    middle = (t >= 100.0 / BAND[1]) & (t <= 0.01 / BAND[0])
    reference = t[middle] ** (-nu) / gamma(1.0 - nu)
    assert np.max(np.abs(response[middle] / reference - 1.0)) < 2e-2


def test_arrays_give_the_elementwise_scalar_results_exactly() -> None:
    rng = np.random.default_rng(3)
    series = rng.normal(size=(50, 31, 31))
    field = OustaloupFilter(-0.7, (0.01, 100.0), 8, 0.01, shape=(31, 31))
    scalar = OustaloupFilter(-0.7, (0.01, 100.0), 8, 0.01)
    for sample in series:
        out = field.update(sample)
        assert scalar.update(sample[4, 17]) == out[4, 17]
    np.testing.assert_array_equal(field.value, out)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"nu": 1.0}, r"nu = 1\.0 is outside the allowed range \(-1\.0, 1\.0\)"),
        ({"band": (0.0, 10.0)}, r"band\[0\] = 0\.0 .*\(0\.0, inf\)"),
        ({"band": (1.0, 400.0)}, r"band\[1\] = 400\.0 .*\(1\.0, 314\.159"),
        ({"band": (1.0,)}, r"band = \(1\.0,\) is not a pair"),
        ({"order": 0}, r"order = 0 .*\[1, 60\]"),
        ({"dt": 0.0}, r"dt = 0\.0 .*\(0\.0, inf\)"),
    ],
)
def test_bad_parameters_are_rejected_with_their_range(kwargs: dict, match: str) -> None:
    arguments = {"nu": 0.5, "band": (0.1, 10.0), "order": 4, "dt": 0.01} | kwargs
    with pytest.raises(ParameterError, match=match):
        OustaloupFilter(**arguments)
