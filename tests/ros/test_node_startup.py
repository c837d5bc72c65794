"""A node process that never finds its peers gives up within lockstep.startup_timeout."""

from __future__ import annotations

import pytest
from fodiff_testing.processes import STATIC_YAML, run_script

pytestmark = pytest.mark.ros

EXIT_FAILED = 1  # a node process's exit code when its run failed (README)


def test_field_without_a_coordinator_gives_up_with_a_clear_message() -> None:
    completed = run_script(
        "run_field.py", "--params", str(STATIC_YAML),
        "--ros-args", "-p", "lockstep.startup_timeout:=2.0",
        timeout=60.0,
    )
    assert completed.returncode == EXIT_FAILED, completed.stderr
    assert "no coordinator appeared within 2.0 s" in completed.stderr
    assert "stepping" not in completed.stderr  # it gave up before step 0
