"""The executor fodiff nodes spin in.

rclpy's EventsExecutor runs the lockstep protocol several times faster than the
SingleThreadedExecutor (benchmarks/README.md); installations whose rclpy lacks it fall back to
the latter.
"""

from __future__ import annotations

from types import ModuleType

from rclpy.context import Context
from rclpy.executors import Executor, SingleThreadedExecutor

events_executor: ModuleType | None
try:
    from rclpy.experimental import events_executor
except ImportError:  # rclpy older than Jazzy
    events_executor = None


def make_executor(context: Context | None = None) -> Executor:
    """Return the fastest single-threaded executor this rclpy offers."""
    if events_executor is not None:
        return events_executor.EventsExecutor(context=context)  # type: ignore[no-any-return]
    return SingleThreadedExecutor(context=context)
