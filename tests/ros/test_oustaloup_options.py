"""The Oustaloup realisations give the same numbers in the ROS graph as headless, bit for bit."""

from __future__ import annotations

import dataclasses

import pytest
from fodiff_bringup.launch import run_in_process
from fodiff_core import driver
from fodiff_core.scenario import Scenario
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = pytest.mark.ros


def _oustaloup(field: bool, control: bool) -> Scenario:
    scenario = short("static")
    return dataclasses.replace(
        scenario,
        field=dataclasses.replace(scenario.field, history="oustaloup" if field else "soe"),
        control=dataclasses.replace(
            scenario.control, integral_method="oustaloup" if control else "trapezoid"
        ),
    )


@pytest.mark.parametrize("intra_process", [True, False], ids=["local bus", "dds"])
def test_both_oustaloup_options_give_the_headless_numbers_in_the_graph(
    intra_process: bool,
) -> None:
    scenario = _oustaloup(field=True, control=True)
    reference = driver.run(scenario)
    default = headless("static")
    assert not (reference.amount == default.amount).all()
    assert not (reference.spray_rates == default.spray_rates).all()
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=intra_process)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


def test_the_oustaloup_integrals_alone_give_the_headless_numbers_over_dds() -> None:
    scenario = _oustaloup(field=False, control=True)
    reference = driver.run(scenario)
    # the field's L1 history is untouched before control starts, the sprays differ after
    assert (reference.amount[:250] == headless("static").amount[:250]).all()
    assert not (reference.spray_rates == headless("static").spray_rates).all()
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)
