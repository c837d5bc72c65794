"""Today's numbers against the fixture stored before the speed work (issue 13), to 1e-10.

The fixture and the command that made it: ``regression_fixture.py`` beside this file.
Each series is compared to 1e-10 relative to its largest magnitude (a series that starts
at 0, as the amount at t = 0, has no relative error of its own there).
"""

import json

import numpy as np
import pytest
from regression_fixture import FIXTURE, RUNS, compute

_RTOL = 1e-10


@pytest.fixture(scope="module")
def current():
    return compute()


@pytest.fixture(scope="module")
def stored():
    with FIXTURE.open(encoding="utf-8") as stream:
        return json.load(stream)


@pytest.mark.parametrize("name", RUNS)
def test_run_matches_the_stored_fixture_to_1e_10_relative(current, stored, name):
    assert sorted(current[name]) == sorted(stored[name])
    for key, expected in stored[name].items():
        reference = np.asarray(expected, dtype=np.float64)
        actual = np.asarray(current[name][key], dtype=np.float64)
        scale = float(np.max(np.abs(reference))) if reference.size else 0.0
        np.testing.assert_allclose(
            actual, reference, rtol=_RTOL, atol=_RTOL * scale, err_msg=f"{name}.{key}"
        )


def test_fixture_holds_the_sprays_of_the_controlled_runs(stored):
    # guards against a fixture made with control off: the test above would then pass
    # with a controller that does nothing
    assert min(stored["static"]["sprayed"]) > 0.0
    assert min(stored["moving"]["sprayed"]) > 0.0
    assert max(stored["static_uncontrolled"]["sprayed"]) == 0.0
