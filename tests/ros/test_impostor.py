"""An impostor publishing well-formed sprays on robot 1's topic is refused: the numbers
equal an undisturbed run, bit for bit, and the refusals are counted and on /events."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from fodiff_bringup.launch import child_environment, run_processes
from fodiff_ros.events import refusals
from fodiff_ros.graph import FIELD_NODE, MONITOR_NODE, spray_topic
from fodiff_testing.processes import stop
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = [pytest.mark.ros, pytest.mark.slow]

IMPOSTOR = Path(__file__).with_name("impostor.py")


def test_an_impostors_sprays_on_a_robots_topic_are_refused_and_change_nothing() -> None:
    impostor = subprocess.Popen([sys.executable, str(IMPOSTOR)], env=child_environment())
    try:
        outcome = run_processes(short("static"), wall_timeout=240.0)
        assert impostor.poll() is None  # it ran through the whole run
    finally:
        stop(impostor)
    assert outcome.complete, outcome.failures
    assert outcome.failures == []
    assert_identical(outcome.result, headless("static"))
    refused = refusals(outcome.events)
    assert refused[FIELD_NODE, spray_topic(1)] > 0
    assert (MONITOR_NODE, spray_topic(1)) not in refused  # the monitor refuses, reports nothing
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
