"""Several sources and an initial field in the field of eq. (10): balance laws and directions.

Integrating eq. (10) over the square with zero-flux walls, no spray and no source gives
``D^{alpha,lam} A = 0`` for the amount ``A(t) = int phi``: with the tempered Caputo
derivative ``e^{-lam t} D^alpha (e^{lam t} A)`` that is ``A(t) = A(0) e^{-lam t}`` (conserved
only for lam = 0). The L1 scheme keeps it exactly: its increments ``A_k - e^{-lam dt} A_{k-1}``
all vanish. The field is linear, so amounts and fields of sources add up.
"""

import dataclasses
import math

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.scenario import PRESETS, Scenario
from fodiff_core.system import FieldStep
from fodiff_testing.runs import short

GAUSSIAN = "exp(-((x-0.3)**2 + (y-0.6)**2)/0.02)"
EXTRA = (
    "[{kind: static, x: 0.25, y: 0.75, amplitude: 12.0, rate: 0.5}, {kind: moving, radius: 0.2}]"
)
STEPS = 250


def _uncontrolled(flat: dict[str, object]) -> Scenario:
    base = {"control.enabled": False, "run.duration": STEPS * 0.004}
    return Scenario.from_parameters({**base, **flat})


def _amounts(scenario: Scenario) -> tuple[np.ndarray, np.ndarray, float]:
    """Amount at t_0..t_n, the sensors at t_n and the wasted amount of an uncontrolled run."""
    step = FieldStep(scenario)
    amounts = [step.state().amount]
    for _ in range(STEPS):
        step.advance([])
        amounts.append(step.state().amount)
    state = step.state()
    return np.array(amounts), np.array(state.sensors), state.wasted


@pytest.mark.parametrize(("lam", "history"), [(1.0, "exact"), (0.0, "exact"), (1.0, "soe")])
def test_an_initial_field_alone_decays_as_its_amount_times_e_to_minus_lambda_t(lam, history):
    scenario = _uncontrolled(
        {
            "source.kind": "none",
            "field.initial": GAUSSIAN,
            "field.lam": lam,
            "field.history": history,
        }
    )
    amounts, sensors, wasted = _amounts(scenario)
    initial = scenario.field.initial_phi()
    assert initial is not None
    weights = np.outer(np.full(31, 1 / 30), np.full(31, 1 / 30))
    weights[[0, -1], :] *= 0.5
    weights[:, [0, -1]] *= 0.5
    assert amounts[0] == pytest.approx(float((weights * initial).sum()), rel=1e-14)
    assert 0.05 < amounts[0] < 0.07  # pi * 0.02 of a gaussian well inside the square
    expected = amounts[0] * np.exp(-lam * 0.004 * np.arange(STEPS + 1))
    tolerance = 1e-12 if history == "exact" else 1e-8  # SOE: its kernel tolerance, 1e-9
    np.testing.assert_allclose(amounts, expected, rtol=tolerance)
    assert wasted == 0.0
    assert sensors.max() < initial.max() * math.exp(-lam * STEPS * 0.004)  # it spread


def test_sources_and_the_initial_field_add_up_in_amount_and_field():
    parts = {
        "single": {},
        "extra": {"source.kind": "none", "source.extra": EXTRA},
        "initial": {"source.kind": "none", "field.initial": GAUSSIAN},
    }
    runs = {name: _amounts(_uncontrolled(flat)) for name, flat in parts.items()}
    together = _amounts(_uncontrolled({"source.extra": EXTRA, "field.initial": GAUSSIAN}))
    total_amount = sum(run[0] for run in runs.values())
    total_phi = sum(run[1] for run in runs.values())
    np.testing.assert_allclose(together[0], total_amount, rtol=1e-12)
    np.testing.assert_allclose(together[1], total_phi, rtol=1e-11, atol=1e-13)
    assert together[2] == 0.0
    # each part holds a positive amount: two sources hold more than one, and so on
    for name in parts:
        assert np.all(runs[name][0][1:] > 0), name


def test_the_amount_of_each_source_is_its_strengths_wherever_it_is():
    # zero-flux walls: D^{alpha,lam} A = sum of the strengths, whatever the positions
    one = _amounts(_uncontrolled({"source.kind": "none", "source.extra": "[{amplitude: 5.0}]"}))
    three = _amounts(
        _uncontrolled(
            {
                "source.kind": "none",
                "source.extra": "[{amplitude: 5.0}, {x: 0.3}, {x: 0.6, y: 0.9}]",
            }
        )
    )
    np.testing.assert_allclose(three[0], 9.0 * one[0], rtol=1e-12)  # (5 + 20 + 20) / 5
    assert not np.allclose(three[1], 9.0 * one[1])  # the fields differ: the sources do not


def test_two_sources_hold_more_pollutant_than_one_under_control():
    base = short("static")
    two = dataclasses.replace(
        base, source=dataclasses.replace(base.source, extra="[{kind: static, x: 0.2, y: 0.8}]")
    )
    one_run, two_run = driver.run(base), driver.run(two)
    k_on = base.control_start_step
    assert np.all(two_run.amount[1:] > one_run.amount[1:])
    # the robots spray more in all (one by one they may not: the cells move differently)
    one_sprayed = one_run.spray_rates[k_on + 1 :].sum(axis=1)
    assert np.all(two_run.spray_rates[k_on + 1 :].sum(axis=1) < one_sprayed)


def test_an_initial_field_adds_its_amount_to_a_controlled_run():
    base = short("static")
    seeded = dataclasses.replace(base, field=dataclasses.replace(base.field, initial=GAUSSIAN))
    plain, start = driver.run(base), driver.run(seeded)
    assert plain.amount[0] == 0.0
    assert start.amount[0] == pytest.approx(math.pi * 0.02, rel=0.02)
    assert np.all(start.amount > plain.amount)
    k_on = base.control_start_step
    # before control the initial field just adds its decaying amount (linearity)
    decay = start.amount[0] * np.exp(-base.field.lam * plain.t[: k_on + 1])
    expected = plain.amount[: k_on + 1] + decay
    np.testing.assert_allclose(start.amount[: k_on + 1], expected, rtol=1e-11)


def test_the_default_scenario_has_a_zero_initial_field_and_one_source():
    assert PRESETS["static"].field.initial == ""
    assert [key for key, _ in PRESETS["moving"].source.sources()] == ["source"]
