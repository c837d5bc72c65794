"""The executor fodiff nodes spin in.

rclpy's EventsExecutor runs the lockstep protocol about seven times faster than the
SingleThreadedExecutor here (measured: 7,500 vs 900 three-hop steps/s in one process, 1,080 vs
340 with six processes); installations whose rclpy lacks it fall back to the latter.
"""

from __future__ import annotations

from rclpy.context import Context
from rclpy.executors import Executor, SingleThreadedExecutor

try:
    from rclpy.experimental import EventsExecutor
except ImportError:  # rclpy older than Jazzy
    EventsExecutor = None


def make_executor(context: Context | None = None) -> Executor:
    """Return the fastest single-threaded executor this rclpy offers."""
    if EventsExecutor is not None:
        return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)
