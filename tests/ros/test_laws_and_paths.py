"""A user's control law and the closed-form paths of eq. (29) give the headless numbers in
the ROS graph: in one process over DDS, and (the law) in a process per node."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from fodiff_bringup.launch import run_in_process, run_processes
from fodiff_core import driver
from fodiff_core.scenario import Scenario
from fodiff_testing.examples import import_examples, saturated
from fodiff_testing.processes import NODE_PROCESSES, STATIC_YAML, run_script
from fodiff_testing.runs import assert_identical, short

pytestmark = pytest.mark.ros

# Four robots around the static source (0.8, 0.2), a turn a second; or heading towards it.
PATHS = {
    "circle": dict(circle_cx=0.8, circle_cy=0.2, circle_radius=0.1, circle_period=1.0),
    "line": dict(line_vx=0.1, line_vy=-0.1),
}


def _along(path: str) -> Scenario:
    base = short("static")
    motion = dataclasses.replace(base.motion, path=path, **PATHS[path])  # type: ignore[arg-type]
    return dataclasses.replace(base, motion=motion)


def test_the_saturated_spray_example_gives_the_headless_numbers_over_dds(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import_examples(monkeypatch)
    scenario = saturated(0.2)
    reference = driver.run(scenario)
    assert reference.spray_rates.min() == -0.2  # the limit acts
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


@NODE_PROCESSES
@pytest.mark.slow
def test_the_saturated_spray_example_gives_the_headless_numbers_in_node_processes(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import_examples(monkeypatch)
    monkeypatch.chdir(tmp_path)  # not the repository: the nodes find examples/ on PYTHONPATH
    scenario = saturated(0.2)
    outcome = run_processes(scenario, wall_timeout=240.0)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, driver.run(scenario))


@pytest.mark.parametrize("path", sorted(PATHS))
def test_a_closed_form_path_gives_the_headless_numbers_over_dds(path: str) -> None:
    scenario = _along(path)
    reference = driver.run(scenario)
    outcome = run_in_process(scenario, wall_timeout=120.0, intra_process=False)
    assert outcome.complete, outcome.failures
    assert_identical(outcome.result, reference)


@pytest.mark.parametrize(
    ("script", "parameter", "named"),
    [
        ("run_actuator.py", "spray.law:=no_such_module_xyz:Law", "spray.law = 'no_such_module_xyz"),
        ("run_field.py", "motion.law:=fopii", "motion.law = 'fopii' is neither a built-in law"),
        ("run_actuator.py", "spray.law_params:=limit=1", "spray.law_params = 'limit=1.0'"),
        ("run_coordinator.py", "motion.path:=circle", "motion.path = 'circle' (motion.circle_cx"),
    ],
)
def test_a_bad_law_or_path_stops_the_node_at_start_naming_the_key(
    script: str, parameter: str, named: str
) -> None:
    args = ["--id", "0"] if script == "run_actuator.py" else []
    completed = run_script(
        script, "--params", str(STATIC_YAML), *args, "--ros-args", "-p", parameter, timeout=60.0
    )
    assert completed.returncode == 2, completed.stderr
    assert named in completed.stderr
