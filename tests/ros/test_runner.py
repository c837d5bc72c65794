"""A node process whose ROS cleanup hangs, holding the GIL, still exits (code 1)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.ros

# A node that finishes at once and whose destruction blocks in C code that holds the GIL
# (PyDLL does not release it), the way Fast DDS's participant teardown once spun here.
HANGING_NODE = textwrap.dedent(
    """
    import ctypes, sys
    from fodiff_ros import runner
    from fodiff_ros.lockstep_node import LockstepNode

    class Hanging(LockstepNode):
        def __init__(self):
            super().__init__("hanging")
            self.finish(0, "done at once")

        def destroy_node(self):
            ctypes.PyDLL(None).sleep(120)

    runner.CLEANUP_SECONDS = 0.5
    sys.exit(runner.run_node(Hanging, []))
    """
)


def test_a_cleanup_that_hangs_holding_the_gil_ends_the_process_with_code_1() -> None:
    completed = subprocess.run(
        [sys.executable, "-c", HANGING_NODE],
        capture_output=True,
        text=True,
        timeout=60.0,
        env=dict(os.environ),
        check=False,
    )
    assert completed.returncode == 1, completed.stderr
    assert "Timeout (0:00:00.500000)!" in completed.stderr
    assert "in destroy_node" in completed.stderr  # where it hung
