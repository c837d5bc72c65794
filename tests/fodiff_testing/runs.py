"""Short scenarios, their headless reference runs, and bit-for-bit comparison of runs."""

from __future__ import annotations

import dataclasses
from functools import cache

import numpy as np
from fodiff_core import driver
from fodiff_core.driver import RunResult
from fodiff_core.scenario import Scenario, preset

# Short runs that still cross t_on = 1.0 s and three coverage refreshes (k = 250, 300, 350).
SHORT_DURATION = 1.4
SERIES = (
    "t", "amount", "l2_norm_nodal", "l2_norm", "peak", "wasted",
    "positions", "centroids", "spray_rates", "refreshed",
)


@cache
def short(name: str) -> Scenario:
    """The preset ``name`` cut to SHORT_DURATION seconds."""
    scenario = preset(name)
    return dataclasses.replace(
        scenario, run=dataclasses.replace(scenario.run, duration=SHORT_DURATION)
    )


@cache
def headless(name: str) -> RunResult:
    """The headless driver's run of ``short(name)``."""
    return driver.run(short(name))


def assert_identical(result: RunResult, reference: RunResult) -> None:
    """Every recorded number of ``result`` equals ``reference`` bit for bit."""
    for series in SERIES:
        got, expected = getattr(result, series), getattr(reference, series)
        assert got.shape == expected.shape, series
        assert np.array_equal(got, expected, equal_nan=True), (
            f"{series} differs: max |diff| = {np.nanmax(np.abs(got - expected))}"
        )
