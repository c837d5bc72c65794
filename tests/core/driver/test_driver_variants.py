"""Driver variants: a lost robot, the SOE history, and argument checks."""

import numpy as np
import pytest
from fodiff_core.driver import run
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import PRESETS, Scenario


def test_lost_robot_stops_reporting_and_the_others_cover_its_cell():
    full = run(PRESETS["static"], duration=2.0)
    lossy = run(PRESETS["static"], duration=2.0, lost={2: 300})
    assert np.array_equal(lossy.amount[:301], full.amount[:301])  # sprays of step 299 applied
    assert np.isnan(lossy.positions[300:, 2]).all()
    assert np.isnan(lossy.spray_rates[300:, 2]).all()
    assert not np.isnan(lossy.positions[300:, [0, 1, 3]]).any()
    # robot 2 sat next to the source: without it the amount stays higher
    assert lossy.amount[-1] > full.amount[-1] + 0.05


def test_losing_every_robot_or_an_unknown_one_is_refused():
    with pytest.raises(ParameterError, match="loses every robot"):
        run(PRESETS["static"], duration=0.1, lost={0: 1, 1: 1, 2: 1, 3: 1})
    with pytest.raises(ParameterError, match=r"lost robot id = 7 is outside the allowed range"):
        run(PRESETS["static"], duration=0.1, lost={7: 1})


def test_default_soe_history_reproduces_the_exact_history_run():
    exact = run(Scenario.from_parameters({"field.history": "exact"}), duration=1.6)
    approx = run(Scenario(), duration=1.6)  # SOE history, kernel tolerance 1e-9
    assert Scenario().field.history == "soe"
    # a relative kernel error of 1e-9 bounds the field's relative error by about as much
    for series in ("amount", "l2_norm_nodal", "spray_rates", "positions"):
        np.testing.assert_allclose(
            getattr(approx, series), getattr(exact, series), rtol=1e-9, atol=1e-12
        )
    assert not np.array_equal(approx.amount, exact.amount)
