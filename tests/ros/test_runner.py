"""How a node process ends: a cleanup that hangs (code 1), Ctrl-C (code 130)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from typing import Any

import pytest
from fodiff_ros.graph import FIELD_NODE
from fodiff_ros.lockstep_node import EXIT_INTERRUPTED
from fodiff_testing.processes import SCRIPTS, STATIC_YAML, run_python, stop
from fodiff_testing.waiting import spin_until
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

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
    completed = run_python(HANGING_NODE)
    assert completed.returncode == 1, completed.stderr
    assert "Timeout (0:00:00.500000)!" in completed.stderr
    assert "in destroy_node" in completed.stderr  # where it hung


# A node whose callback publishes after the context was shut down under it, as Ctrl-C does
# while a callback runs (rclpy then raises, e.g. "publisher's context is invalid").
SHUT_DOWN_UNDER_A_CALLBACK = textwrap.dedent(
    """
    import sys
    from fodiff_ros import runner
    from fodiff_ros.lockstep_node import LockstepNode
    from std_msgs.msg import String

    class ShutDownUnderIt(LockstepNode):
        def __init__(self):
            super().__init__("shut_down_under_it")
            self.publisher = self.create_publisher(String, "shut_down_under_it", 10)
            self.timer = self.create_timer(0.01, self.publish_after_shutdown)

        def publish_after_shutdown(self):
            self.context.try_shutdown()
            self.publisher.publish(String(data="too late"))

    sys.exit(runner.run_node(ShutDownUnderIt, []))
    """
)


def test_a_callback_failing_because_ctrl_c_shut_the_context_down_ends_with_code_130() -> None:
    completed = run_python(SHUT_DOWN_UNDER_A_CALLBACK)
    assert completed.returncode == EXIT_INTERRUPTED, completed.stderr
    assert "Exception in 'timers' callback" in completed.stderr  # the callback did fail


def test_ctrl_c_ends_a_node_process_with_code_130(rclpy_context: Any) -> None:
    watcher = Node("ctrl_c_watcher", context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(watcher)
    field = subprocess.Popen(
        [sys.executable, str(SCRIPTS / "run_field.py"), "--params", str(STATIC_YAML)],
        env=dict(os.environ),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        # the node is up (it waits for the coordinator and the robots, which never come)
        assert spin_until(executor, lambda: FIELD_NODE in watcher.get_node_names(), timeout=60.0)
        field.send_signal(signal.SIGINT)
        field.wait(timeout=30.0)
    finally:
        stop(field)
        executor.shutdown()
        watcher.destroy_node()
    assert field.returncode == EXIT_INTERRUPTED
