"""The platform's options (sensing.*) give the same numbers in the ROS graph as headless."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from fodiff_bringup.bag import read_run
from fodiff_bringup.launch import run_in_process, run_processes
from fodiff_core import driver
from fodiff_core.scenario import Scenario, SensingSettings
from fodiff_testing.processes import NODE_PROCESSES
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = pytest.mark.ros


def _sensing(**settings: object) -> Scenario:
    scenario = short("static")
    return dataclasses.replace(scenario, sensing=SensingSettings(**settings))  # type: ignore[arg-type]


def test_a_9x9_network_over_dds_and_its_bag_equal_the_headless_driver(tmp_path: Path) -> None:
    scenario = _sensing(network_x=9, network_y=9)
    reference = driver.run(scenario)
    assert not (reference.spray_rates == headless("static").spray_rates).all()
    bag = tmp_path / "bag"
    outcome = run_in_process(scenario, bag=bag, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)
    assert_identical(read_run(bag, scenario), reference)


@pytest.mark.parametrize("intra_process", [True, False], ids=["local bus", "dds"])
def test_noisy_sensors_give_the_headless_numbers_in_the_graph(intra_process: bool) -> None:
    scenario = _sensing(noise_std=0.05, noise_seed=3)
    reference = driver.run(scenario)
    assert not (reference.spray_rates == headless("static").spray_rates).all()
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=intra_process)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


def test_onboard_sensing_gives_the_headless_numbers_over_dds() -> None:
    scenario = _sensing(onboard="footprint", onboard_radius=0.001, noise_std=0.05, noise_seed=3)
    reference = driver.run(scenario)
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


def test_onboard_sensing_over_a_noisy_9x9_network_over_dds_and_its_bag_equal_headless(
    tmp_path: Path,
) -> None:
    # FieldState carries every interior node (the onboard readings), the CVT picks the 9x9
    scenario = _sensing(network_x=9, network_y=9, onboard="point", noise_std=0.05, noise_seed=3)
    reference = driver.run(scenario)
    network = driver.run(_sensing(network_x=9, network_y=9, noise_std=0.05, noise_seed=3))
    assert not (reference.spray_rates == network.spray_rates).all()
    bag = tmp_path / "bag"
    outcome = run_in_process(scenario, bag=bag, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)
    assert_identical(read_run(bag, scenario), reference)


@pytest.mark.slow
@NODE_PROCESSES
def test_onboard_sensing_over_a_9x9_network_gives_the_headless_numbers_node_per_process() -> None:
    scenario = _sensing(network_x=9, network_y=9, onboard="footprint", noise_std=0.05)
    reference = driver.run(scenario)
    outcome = run_processes(scenario, wall_timeout=180.0)
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, reference)


def test_an_open_loop_path_gives_the_headless_numbers_over_dds() -> None:
    base = short("static")
    motion = dataclasses.replace(
        base.motion,
        path="waypoints",
        waypoints="0.6, 0.5, 0.2, 0.5, 0.8, 0.9, 0.2, 0.9, 0.8; "
        "1.2, 0.75, 0.2, 0.2, 0.5, 0.8, 0.5, 0.5, 0.5",
    )
    scenario = dataclasses.replace(base, motion=motion)
    reference = driver.run(scenario)
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)
