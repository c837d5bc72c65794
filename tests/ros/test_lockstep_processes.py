"""Every node in its own process, started through the entry scripts: still bit-identical."""

from __future__ import annotations

import pytest
from fodiff_bringup.launch import run_processes
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ACTUATORS = [f"actuator_{i}" for i in range(4)]


def test_processes_started_field_first_equal_headless_driver() -> None:
    outcome = run_processes(
        short("static"),
        order=["field", "coordinator", *ACTUATORS],
        start_delay=0.3,
        wall_timeout=180.0,
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, headless("static"))


def test_processes_started_actuators_first_equal_headless_driver() -> None:
    outcome = run_processes(
        short("moving"),
        order=[*ACTUATORS, "coordinator", "field"],
        start_delay=0.3,
        wall_timeout=180.0,
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, headless("moving"))
