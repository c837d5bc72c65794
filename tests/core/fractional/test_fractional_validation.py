"""Bad parameters and bad samples: ValueErrors naming the parameter, value and range."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.errors import FodiffError
from fodiff_core.fractional import CaputoL1, IntegralSpec, make_integral


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"alpha": 1.0}, r"alpha = 1\.0 is outside the allowed range \(0\.0, 1\.0\)"),
        ({"alpha": 0.0}, r"alpha = 0\.0 is outside the allowed range \(0\.0, 1\.0\)"),
        ({"lam": -0.5}, r"lam = -0\.5 is outside the allowed range \[0\.0, inf\)"),
        ({"dt": 0.0}, r"dt = 0\.0 is outside the allowed range \(0\.0, inf\)"),
        ({"dt": float("nan")}, r"dt = nan is not finite"),
        ({"shape": (31, 0)}, r"CaputoL1\.shape\[1\] = 0 is outside the allowed range \[1, inf\)"),
    ],
)
def test_caputo_rejects_bad_parameters(kwargs: dict, match: str) -> None:
    arguments = {"alpha": 0.7, "dt": 0.01} | kwargs
    with pytest.raises(ValueError, match=match):
        CaputoL1(**arguments)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"order": 0.0}, r"IntegralSpec\.order = 0\.0 .*\(0\.0, 1\.0\]"),
        ({"order": 1.5}, r"IntegralSpec\.order = 1\.5 .*\(0\.0, 1\.0\]"),
        ({"method": "simpson"}, r"IntegralSpec\.method = 'simpson' is not one of 'grunwald', "),
        ({"history": None}, r"IntegralSpec\.history = None is not one of ExactHistory"),
    ],
)
def test_integral_spec_rejects_bad_parameters(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        IntegralSpec(**({"order": 0.5} | kwargs))


def test_make_integral_rejects_non_positive_dt() -> None:
    with pytest.raises(ValueError, match=r"dt = -0\.1 is outside the allowed range \(0\.0, inf\)"):
        make_integral(IntegralSpec(0.5), -0.1)


@pytest.mark.parametrize(
    "operator",
    [CaputoL1(0.7, 0.01, shape=(2, 2)), make_integral(IntegralSpec(0.5), 0.01, (2, 2))],
    ids=["caputo", "integral"],
)
def test_samples_with_nan_or_the_wrong_shape_are_rejected(operator) -> None:
    name = type(operator).__name__
    bad = np.ones((2, 2))
    bad[1, 0] = np.nan
    with pytest.raises(
        ValueError,
        match=rf"{name}\.update\(sample\) has the non-finite value "
        r"nan at index \(1, 0\)",
    ):
        operator.update(bad)
    with pytest.raises(
        ValueError,
        match=rf"{name}\.update\(sample\) has shape \(3,\); "
        r"allowed: the operator's shape \(2, 2\)",
    ):
        operator.update(np.ones(3))
    with pytest.raises(ValueError, match=rf"{name}\.update\(sample\) = 'a' is not a real array"):
        operator.update("a")
    assert operator.step == -1  # rejected samples are not committed


def test_memory_before_the_initial_value_is_refused() -> None:
    with pytest.raises(FodiffError, match=r"call update\(f_0\) first"):
        CaputoL1(0.7, 0.01).memory()
