"""Headless runs of the paper's scenarios: mass balance, control effect, determinism, output."""

import json
import math

import numpy as np
import pytest
from fodiff_core.driver import paper_table, run
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import CaputoL1
from fodiff_core.scenario import PRESETS


@pytest.fixture(scope="module")
def runs():
    """The four presets at full length (6 s, 1500 steps each), run once for the module."""
    return {name: run(scenario) for name, scenario in PRESETS.items()}


def _scalar_mass_balance(scenario, n_steps):
    """Total amount by the scalar L1 recursion: D^{alpha,lam} M = s(t), zero-flux walls."""
    settings, source = scenario.field, scenario.source
    operator = CaputoL1(settings.alpha, settings.dt, settings.lam)
    operator.update(0.0)
    amounts = [0.0]
    for n in range(1, n_steps + 1):
        strength = source.amplitude * math.exp(-source.rate * n * settings.dt)
        amount = (float(operator.memory()) + strength) / operator.c0  # implicit L1 step
        operator.update(amount)
        amounts.append(amount)
    return np.array(amounts)


@pytest.mark.parametrize("name", ["static_uncontrolled", "moving_uncontrolled"])
def test_uncontrolled_amount_obeys_the_scalar_mass_balance_to_round_off(runs, name):
    result = runs[name]
    expected = _scalar_mass_balance(PRESETS[name], result.n_steps)
    assert result.n_steps == 1500
    np.testing.assert_allclose(result.amount, expected, rtol=1e-11, atol=1e-13)
    assert result.wasted[-1] == 0.0


def test_uncontrolled_amount_is_close_to_the_closed_form(runs):
    # lam = 1, s = 20 e^{-t}: D^alpha (e^t M) = 20, so M(t) = 20 e^{-t} t^alpha / Gamma(1+alpha)
    result = runs["static_uncontrolled"]
    rows = paper_table(result)
    exact = [20 * math.exp(-t) * t**0.7 / math.gamma(1.7) for t in range(1, 7)]
    np.testing.assert_allclose([row.amount for row in rows], exact, rtol=2e-3)


def test_moving_and_static_uncontrolled_amounts_agree_but_fields_differ(runs):
    static, moving = runs["static_uncontrolled"], runs["moving_uncontrolled"]
    np.testing.assert_allclose(moving.amount, static.amount, rtol=1e-11)
    assert abs(moving.l2_norm_nodal[-1] - static.l2_norm_nodal[-1]) > 1e-3


@pytest.mark.parametrize("name", ["static", "moving"])
def test_control_lowers_the_amount_from_two_seconds_on(runs, name):
    controlled = paper_table(runs[name])
    uncontrolled = paper_table(runs[f"{name}_uncontrolled"])
    assert [row.t for row in controlled] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert all(math.isfinite(row.amount) for row in controlled)
    assert controlled[0].amount == uncontrolled[0].amount  # control starts at t = 1 s
    for done, free in zip(controlled[1:], uncontrolled[1:], strict=True):
        assert done.amount < 0.9 * free.amount
        assert done.l2_norm_nodal < free.l2_norm_nodal


def test_robots_stay_put_before_t_on_and_in_the_square_after(runs):
    result = runs["static"]
    start = np.array(PRESETS["static"].robots.positions())
    assert np.array_equal(result.positions[250], start)
    assert not np.array_equal(result.positions[251], start)
    assert ((result.positions >= 0.0) & (result.positions <= 1.0)).all()
    assert np.flatnonzero(result.refreshed).tolist() == list(range(250, 1501, 50))
    assert (result.spray_rates[:250] == 0.0).all()
    assert (result.spray_rates[250:] <= 0.0).all()


def test_a_run_repeated_is_bit_identical(runs):
    again = run(PRESETS["static"], duration=2.0)
    first = runs["static"]
    for name in ("amount", "l2_norm_nodal", "l2_norm", "peak", "wasted", "spray_rates"):
        assert np.array_equal(getattr(again, name), getattr(first, name)[:501]), name
    assert np.array_equal(again.positions, first.positions[:501])


def test_samples_come_every_0_2_s_from_t0(runs):
    samples = runs["static"].samples()
    assert len(samples) == 31
    assert [sample["t"] for sample in samples] == [k * 0.004 for k in range(0, 1501, 50)]
    assert samples[5]["amount"] == runs["static"].amount[250]
    assert len(runs["static"].samples(every=1.0)) == 7
    with pytest.raises(ParameterError, match=r"every = 0\.003 is not a whole number"):
        runs["static"].samples(every=0.003)


def test_json_output_has_the_schema_and_refuses_to_overwrite(runs, tmp_path):
    path = tmp_path / "static.json"
    runs["static"].to_json(path)
    document = json.loads(path.read_text(encoding="utf-8"))
    assert set(document) == {"scenario", "control", "samples"}
    assert (document["scenario"], document["control"]) == ("static", True)
    assert len(document["samples"]) == 31
    assert set(document["samples"][0]) == {"t", "amount", "l2_norm_nodal", "l2_norm", "wasted"}
    assert document["samples"][-1]["amount"] == runs["static"].amount[-1]
    with pytest.raises(FileExistsError):
        runs["static_uncontrolled"].to_json(path)
    runs["static_uncontrolled"].to_json(path, overwrite=True)
    assert json.loads(path.read_text(encoding="utf-8"))["control"] is False


def test_progress_hook_is_called_every_n_steps_and_at_the_end():
    calls = []
    run(
        PRESETS["static"],
        duration=0.1,
        progress=lambda k, n: calls.append((k, n)),
        progress_every=10,
    )
    assert calls == [(10, 25), (20, 25), (25, 25)]


def test_duration_must_be_a_whole_number_of_steps():
    with pytest.raises(ParameterError, match=r"duration = 0\.001 is not a whole number"):
        run(PRESETS["static"], duration=0.001)
