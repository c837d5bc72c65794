"""What the three lockstep nodes share: wall-clock watchdog, rejection counting, finishing.

Timeouts are measured on the steady (wall) clock, never on simulated time: a wait is bounded
in seconds of real time whatever the simulation does.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from fodiff_core.scenario import ParamSpec
from fodiff_ros.errors import MessageError
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.timer import Timer

T = TypeVar("T")

TIMEOUT_SPEC = ParamSpec(
    name="lockstep.timeout",
    type="float",
    default=5.0,
    description="longest wait for one lockstep message before its sender is declared lost, "
    "in seconds of wall time",
    low=0.0,
    high=3600.0,
    low_open=True,
)
STARTUP_TIMEOUT_SPEC = ParamSpec(
    name="lockstep.startup_timeout",
    type="float",
    default=60.0,
    description="longest wait for the first lockstep message (other nodes starting, discovery), "
    "in seconds of wall time",
    low=0.0,
    high=3600.0,
    low_open=True,
)

# How long each wait is, in multiples of lockstep.timeout T. A wait that depends on another
# node's wait must outlast it, or a slow robot would make a healthy node look lost:
# - the coordinator waits T for the robots' states, from FieldState(k)'s arrival;
# - the field waits 2T for the sprays (the coordinator's T, then the robots' reply);
# - the coordinator waits 3T for the next FieldState (the field's 2T, and more);
# - an actuator waits 4T for the next CoverageState (the field's 2T, the coordinator's T).
STATE_WAIT = 1
SPRAY_WAIT = 2
FIELD_WAIT = 3
COVERAGE_WAIT = 4

# Exit codes of a node process.
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_PARAMETER = 2


def with_sim_time(overrides: Sequence[Parameter] | None) -> list[Parameter]:
    """Parameter overrides that put a node on simulated time (/clock), plus ``overrides``."""
    return [Parameter("use_sim_time", value=True), *(overrides or ())]


class LockstepNode(Node):
    """A node of the lockstep protocol: it finishes with an exit code and counts bad input."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.finished = False
        self.exit_code = EXIT_OK
        self.rejected: Counter[str] = Counter()
        # Called with every snapshot the node publishes (an in-process monitor's tap).
        self.observers: list[Callable[[Any], None]] = []
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._last_progress = time.monotonic()

    def steady_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        """A timer on wall time (unaffected by /clock)."""
        return self.create_timer(period, callback, clock=self._steady)

    def progressed(self) -> None:
        """Note that the protocol moved on (restarts the watchdog)."""
        self._last_progress = time.monotonic()

    def waited(self) -> float:
        """Wall seconds since the protocol last moved on."""
        return time.monotonic() - self._last_progress

    def report(self, snapshot: Any) -> None:
        """Hand a snapshot this node just published to its observers."""
        for observer in self.observers:
            observer(snapshot)

    def accept(self, topic: str, convert: Callable[..., T], *args: Any) -> T | None:
        """``convert(*args)`` of a message from ``topic``; None once rejected and counted."""
        try:
            return convert(*args)
        except MessageError as err:
            self.reject(topic, err)
            return None

    def reject(self, topic: str, error: MessageError) -> None:
        """Count and log a malformed message; the node goes on."""
        self.rejected[topic] += 1
        self.get_logger().warning(
            f"rejected message #{self.rejected[topic]} on {topic}: {error}",
            throttle_duration_sec=1.0,
        )

    def finish(self, exit_code: int = EXIT_OK, reason: str = "") -> None:
        """End this node's part of the run."""
        if self.finished:
            return
        self.finished = True
        self.exit_code = exit_code
        if reason:
            log = self.get_logger().info if exit_code == EXIT_OK else self.get_logger().error
            log(reason)
