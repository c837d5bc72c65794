"""A 16-robot headless run against its result stored before the swarm work (commit b8a9973).

The static scenario for 1.4 s (control from 1 s, coverage refreshes at k = 250, 300, 350)
with 16 robots started on a regular grid. The stored file was written once by
``write_reference``; new code has to reproduce it to 1e-10 relative.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from fodiff_core import driver
from fodiff_core.scenario import preset, swarm

REFERENCE = Path(__file__).parent / "data" / "swarm16_reference.npz"
SERIES = ("amount", "l2_norm_nodal", "peak", "wasted", "positions", "centroids", "spray_rates")


def compute() -> dict[str, np.ndarray]:
    """The recorded series of the run, by the code under test."""
    static = preset("static")
    scenario = swarm(static, 16)
    result = driver.run(
        dataclasses.replace(scenario, run=dataclasses.replace(static.run, duration=1.4))
    )
    return {name: getattr(result, name) for name in SERIES}


def write_reference() -> None:
    """Store ``compute()`` once (refuses to overwrite the reference)."""
    with REFERENCE.open("xb") as stream:
        np.savez_compressed(stream, **compute())


def test_sixteen_robot_run_matches_the_reference() -> None:
    now = compute()
    with np.load(REFERENCE) as stored:
        assert sorted(stored) == sorted(now)
        for name in SERIES:
            np.testing.assert_allclose(now[name], stored[name], rtol=1e-10, atol=0, err_msg=name)
    # guard: the robots moved and sprayed after t_on
    assert not np.allclose(now["positions"][-1], now["positions"][0])
    assert np.all(now["spray_rates"][251:] < 0)
