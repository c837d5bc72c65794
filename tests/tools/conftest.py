"""Fixtures of the tools' tests (echo, replay, report): one short recorded run per session."""

from __future__ import annotations

import dataclasses

# A missing rclpy or fodiff_msgs (a broken build) fails these tests, never skips them.
import fodiff_msgs  # noqa: F401
import pytest
import rclpy  # noqa: F401
from fodiff_bringup.launch import run_in_process
from fodiff_core.scenario import preset
from fodiff_testing.domains import reserved_domain
from tools_support import PROCESS_TIMEOUT, RECORDED_DURATION, Recorded


@pytest.fixture(scope="session")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    """The static scenario cut to RECORDED_DURATION, run in one process and recorded."""
    scenario = preset("static")
    scenario = dataclasses.replace(
        scenario, run=dataclasses.replace(scenario.run, duration=RECORDED_DURATION)
    )
    folder = tmp_path_factory.mktemp("recorded")
    bag, summary = folder / "bag", folder / "run.json"
    with pytest.MonkeyPatch.context() as patch, reserved_domain() as domain:
        patch.setenv("ROS_DOMAIN_ID", str(domain))
        patch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        outcome = run_in_process(scenario, bag=bag, wall_timeout=PROCESS_TIMEOUT)
    assert outcome.complete, outcome.failures
    outcome.result.to_json(summary)
    return Recorded(scenario, outcome.result, bag, summary)
