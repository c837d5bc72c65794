"""The lockstep protocol's lifecycle, shared by the three nodes: waits, watchdog, finishing.

The waits and their multiples of ``lockstep.timeout`` are stated in docs/architecture.md
("The lockstep protocol"). Timeouts are measured on the steady (wall) clock, never on
simulated time: a wait is bounded in seconds of real time whatever the simulation does.
Sending and listening are ``fodiff_ros.transport``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from fodiff_core.scenario import ParamSpec
from fodiff_msgs.msg import RunEvent
from rclpy.timer import Timer

from fodiff_ros.errors import MessageError
from fodiff_ros.events import NO_ROBOT, EventKind, RunEventData, run_event_data, run_event_msg
from fodiff_ros.graph import EVENTS_TOPIC
from fodiff_ros.qos import LOCKSTEP
from fodiff_ros.transport import TransportNode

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

# Longest wall time between two watchdog checks, in seconds. A timer tick costs about as much
# CPU as a step's messages (docs/design-notes.md), so the checks come often only before the
# lockstep starts, when they gate it (discovery, an actuator's duplicate check); once it runs
# they only look for timeouts, and a lost robot may be declared up to a period late.
STARTUP_WATCHDOG_PERIOD = 0.1
STEPPING_WATCHDOG_PERIOD = 1.0

# Exit codes of a node process.
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_PARAMETER = 2
EXIT_INTERRUPTED = 130  # Ctrl-C or SIGTERM, as shells report a SIGINT

# Wall seconds between two REFUSED events of one topic (each carries the count so far).
REFUSED_EVENT_PERIOD = 1.0


class LockstepNode(TransportNode):
    """A node of the lockstep protocol: bounded waits, and an exit code when it finishes."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.finished = False
        self.exit_code = EXIT_OK
        self.started = False  # the lockstep runs (see start_stepping)
        self._watchdog: tuple[Timer, float] | None = None  # its timer and timeout
        self._last_progress = time.monotonic()
        self.dt_ns = 1  # the step in nanoseconds, set by the node once it knows its scenario
        self.events_publisher = self.create_publisher(RunEvent, EVENTS_TOPIC, LOCKSTEP)
        self._refusal_reported: dict[str, float] = {}  # topic -> wall time of its last event

    def event_step(self) -> int:
        """The step this node is at (stamps its REFUSED events)."""
        return 0

    def listen_events(self, handler: Callable[[RunEventData], None], robot_count: int) -> None:
        """Call ``handler`` with every event on /events (a graph of ``robot_count`` robots)."""
        self.listen(RunEvent, EVENTS_TOPIC, LOCKSTEP, handler, run_event_data, robot_count)

    def report_event(self, event: RunEventData) -> None:
        """Publish ``event`` on /events (and post it on the bus)."""
        self.send(self.events_publisher, event, run_event_msg, self.dt_ns)

    def report_change(self, kind: EventKind, robot_id: int, step: int, detail: str) -> None:
        """Report robot ``robot_id`` lost or rejoined from ``step`` on."""
        self.report_event(RunEventData(kind, self.get_name(), robot_id, step, detail=detail))

    def reject(self, topic: str, error: MessageError) -> None:
        """Count and log a refused message; report the count on /events (throttled)."""
        super().reject(topic, error)
        now = time.monotonic()
        if now - self._refusal_reported.get(topic, -REFUSED_EVENT_PERIOD) >= REFUSED_EVENT_PERIOD:
            self._refusal_reported[topic] = now
            count = self.rejected[topic]
            self.report_event(
                RunEventData(
                    EventKind.REFUSED, self.get_name(), NO_ROBOT, self.event_step(), topic,
                    count, str(error),
                )
            )

    def watchdog(self, callback: Callable[[], None], timeout: float) -> Timer:
        """A wall-time timer for waits of ``timeout`` seconds.

        It ticks every ``min(STARTUP_WATCHDOG_PERIOD, timeout / 4)`` seconds, and from
        ``start_stepping`` on every ``min(STEPPING_WATCHDOG_PERIOD, timeout / 4)``: rarely,
        since ticks cost CPU, yet at least four times a timeout.
        """
        timer = self.steady_timer(min(STARTUP_WATCHDOG_PERIOD, timeout / 4), callback)
        self._watchdog = (timer, timeout)
        return timer

    def start_stepping(self) -> None:
        """Note that the lockstep runs: from now on the watchdog ticks less often."""
        if self.started:
            return
        self.started = True
        if self._watchdog is not None:
            timer, timeout = self._watchdog
            period = min(STEPPING_WATCHDOG_PERIOD, timeout / 4)
            timer.timer_period_ns = round(period * 1e9)

    def progressed(self) -> None:
        """Note that the protocol moved on (restarts the watchdog)."""
        self._last_progress = time.monotonic()

    def waited(self) -> float:
        """Wall seconds since the protocol last moved on."""
        return time.monotonic() - self._last_progress

    def finish(self, exit_code: int = EXIT_OK, reason: str = "") -> None:
        """End this node's part of the run."""
        if self.finished:
            return
        self.finished = True
        self.exit_code = exit_code
        if reason:
            log = self.get_logger().info if exit_code == EXIT_OK else self.get_logger().error
            log(reason)
