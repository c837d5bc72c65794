"""Points keyed by their whole scenario; the summary metrics of a run."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.scenario import preset, with_run_options
from fodiff_experiments.errors import SpecError
from fodiff_experiments.metrics import amount_integral, summarise
from fodiff_experiments.points import make_point, make_points, scenario_key


def test_key_depends_on_every_parameter_not_only_the_swept_ones() -> None:
    static = with_run_options(preset("static"), duration=1.2)
    point = make_point(static, {"spray.gamma": 0.5})
    assert point.key == make_point(static, {"spray.gamma": 0.5}).key
    assert point.key == scenario_key(point.scenario)
    assert len(point.key) == 16
    longer = make_point(with_run_options(preset("static"), duration=1.6), {"spray.gamma": 0.5})
    moving = make_point(with_run_options(preset("moving"), duration=1.2), {"spray.gamma": 0.5})
    assert len({point.key, longer.key, moving.key}) == 3
    assert point.scenario.spray.gamma == 0.5
    assert moving.scenario.source.kind == "moving"  # the other parameters are the base's


def test_combinations_that_reach_the_same_scenario_run_once() -> None:
    static = preset("static")
    points = make_points(static, [{"spray.gamma": 0.7}, {"spray.gamma": 0.5}, {}])
    assert len(points) == 2  # gamma 0.7 is the preset's own value, as is the empty change
    assert [point.label() for point in points] == ["spray.gamma=0.7", "spray.gamma=0.5"]


def test_a_combination_that_is_no_valid_scenario_is_refused_before_running() -> None:
    with pytest.raises(SpecError, match=r"point field\.dt=0\.003: control\.t_on = 1\.0 is not "
                       r"a whole number of time steps"):
        make_point(preset("static"), {"field.dt": 0.003})


def test_summary_of_a_run_matches_its_series() -> None:
    scenario = with_run_options(preset("static"), duration=2.0)
    result = driver.run(scenario)
    summary = summarise(result)
    k_on, k_end = 250, 500
    assert summary["final_amount"] == result.amount[k_end]
    assert summary["amount_2s"] == result.amount[k_end]
    assert summary["amount_3s"] is None
    assert summary["amount_4s"] is None
    expected = 0.004 * (result.amount[k_on:].sum() - (result.amount[k_on] + result.amount[-1]) / 2)
    assert summary["amount_integral"] == pytest.approx(expected, rel=1e-12)
    assert summary["sprayed"] == pytest.approx(-0.004 * result.spray_rates[:-1].sum(), rel=1e-12)
    assert summary["sprayed"] > 0.0
    assert summary["wasted"] == result.wasted[-1]


def test_sprayed_is_the_whole_capacity_once_it_runs_out() -> None:
    scenario = with_run_options(preset("static"), duration=2.0)
    # Unlimited, the four robots spray 0.034, 0.004, 0.70 and 0.037 in 2 s: a capacity of
    # 0.003 runs out for each of them.
    scenario = dataclasses.replace(
        scenario, spray=dataclasses.replace(scenario.spray, capacity=0.003)
    )
    summary = summarise(driver.run(scenario))
    assert summary["sprayed"] == pytest.approx(4 * 0.003, rel=1e-12)


def test_uncontrolled_run_sprays_nothing_and_integrates_the_closed_form() -> None:
    scenario = with_run_options(preset("static"), duration=2.0, no_control=True)
    result = driver.run(scenario)
    assert summarise(result)["sprayed"] == 0.0
    assert amount_integral(result) == pytest.approx(
        float(np.trapezoid(result.amount[250:], dx=0.004)), rel=1e-15
    )
