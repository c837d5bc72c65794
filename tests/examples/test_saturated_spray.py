"""examples/saturated_spray.py: a user's spray law, saturated at a rate limit, run headless."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_testing.examples import import_examples, saturated

LIMIT = 0.2  # below the proportional law's fastest rate (0.38) in the short static run


@pytest.fixture(autouse=True)
def _examples(monkeypatch: pytest.MonkeyPatch) -> None:
    import_examples(monkeypatch)


def _proportional() -> driver.RunResult:
    base = saturated(LIMIT)
    return driver.run(
        dataclasses.replace(base, spray=dataclasses.replace(base.spray, law="p", law_params=""))
    )


def test_the_saturated_spray_sprays_no_faster_than_its_limit_and_less_than_unsaturated():
    limited = driver.run(saturated(LIMIT))
    free = _proportional()
    assert limited.spray_rates.min() == -LIMIT  # the limit is reached, and held
    assert free.spray_rates.min() < -LIMIT
    assert -limited.spray_rates.sum() < -free.spray_rates.sum()
    assert limited.amount[-1] > free.amount[-1]  # less neutraliser, more pollutant left


def test_a_limit_never_reached_is_the_built_in_proportional_law_bit_for_bit():
    unreached = driver.run(saturated(1e9))
    free = _proportional()
    for series in ("amount", "l2_norm_nodal", "positions", "spray_rates"):
        assert np.array_equal(getattr(unreached, series), getattr(free, series)), series


def test_a_limit_the_law_refuses_stops_the_run_at_start_naming_the_key():
    with pytest.raises(
        ParameterError,
        match=r"spray\.law = 'examples\.saturated_spray:SaturatedSpray': SaturatedSpray\(gains, "
        r"dt, robots, \*\*spray\.law_params\) failed: ParameterError: limit = -1\.0 is outside "
        r"the allowed range \(0\.0, inf\)",
    ):
        driver.run(saturated(-1.0))


def test_the_example_needs_its_limit():
    base = saturated(LIMIT)
    with pytest.raises(
        ParameterError,
        match=r"spray\.law_params = '': .*missing a required "
        r"argument: 'limit'",
    ):
        dataclasses.replace(base, spray=dataclasses.replace(base.spray, law_params=""))
