"""Several sources, an initial field and onboard sensing over a 9x9 network: the ROS graph's
numbers equal the headless driver's, in one process and with every node in its own."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.launch import run_in_process, run_processes
from fodiff_core import driver
from fodiff_core.scenario import Scenario, SensingSettings
from fodiff_testing.processes import NODE_PROCESSES, run_script
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = pytest.mark.ros

EXTRA = "[{kind: static, x: 0.2, y: 0.8, amplitude: 10.0}, {kind: moving, radius: 0.15}]"


def _with(scenario: Scenario, *, extra: str = "", initial: str = "") -> Scenario:
    return dataclasses.replace(
        scenario,
        source=dataclasses.replace(scenario.source, extra=extra),
        field=dataclasses.replace(scenario.field, initial=initial),
    )


def test_extra_sources_and_an_initial_expression_give_the_headless_numbers_over_dds() -> None:
    scenario = _with(short("static"), extra=EXTRA, initial="2.0*exp(-((x-0.6)**2+y**2)/0.05)")
    reference = driver.run(scenario)
    assert np.all(reference.amount > headless("static").amount)
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


def test_onboard_sensing_over_a_9x9_network_gives_the_headless_numbers_over_dds() -> None:
    base = short("static")
    scenario = dataclasses.replace(
        base, sensing=SensingSettings(network_x=9, network_y=9, onboard="footprint")
    )
    reference = driver.run(scenario)
    assert not np.array_equal(reference.spray_rates, headless("static").spray_rates)
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


@pytest.mark.slow
@NODE_PROCESSES
def test_a_relative_npy_path_reaches_every_node_process_as_the_same_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    values = np.random.default_rng(7).random((31, 31))
    np.save(tmp_path / "phi0.npy", values)
    monkeypatch.chdir(tmp_path)  # the scenario is read here ...
    scenario = _with(short("moving"), extra=EXTRA, initial="phi0.npy")
    monkeypatch.undo()  # ... and the nodes start elsewhere, where no phi0.npy is
    assert not Path("phi0.npy").exists()
    assert scenario.field.initial == str(tmp_path / "phi0.npy")
    reference = driver.run(scenario)
    assert reference.amount[0] > 0.0
    outcome = run_processes(scenario, wall_timeout=180.0)
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, reference)


@pytest.mark.parametrize(
    ("body", "named"),
    [
        (
            "source:\n  extra: |\n    - {kind: static, x: 0.2}\n    - {kind: moving, x: 1.5}\n",
            r"source.extra[1].x = 1.5 is outside the allowed range [0.0, 1.0]",
        ),
        ("field:\n  initial: 'exp(x).conj()'\n", "field.initial: 'exp(x).conj()' is not allowed"),
        ("field:\n  initial: nowhere/phi0.npy\n", "nowhere/phi0.npy' cannot be read as a .npy"),
    ],
    ids=["extra source", "initial expression", "initial file"],
)
def test_a_parameter_file_with_a_bad_source_or_initial_field_stops_the_node_naming_the_key(
    tmp_path: Path, body: str, named: str
) -> None:
    parameters = tmp_path / "bad.yaml"
    indented = "".join(f"    {line}\n" for line in body.splitlines())
    parameters.write_text(f"/**:\n  ros__parameters:\n{indented}", encoding="utf-8")
    completed = run_script("run_field.py", "--params", str(parameters), timeout=60.0)
    assert completed.returncode == 2, completed.stderr
    assert named in completed.stderr
