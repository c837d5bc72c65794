"""What the lockstep nodes share: sending and listening, watchdog, rejection counting, finishing.

Timeouts are measured on the steady (wall) clock, never on simulated time: a wait is bounded
in seconds of real time whatever the simulation does.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from typing import Any, TypeVar

from fodiff_core.scenario import ParamSpec
from rclpy.clock import Clock
from rclpy.clock_type import ClockType
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile
from rclpy.timer import Timer

from fodiff_ros.errors import MessageError
from fodiff_ros.local_bus import LocalBus
from fodiff_ros.wire import decode, encode, type_name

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

# Longest wall time between two watchdog checks, in seconds. One tick of an rclpy timer costs
# the EventsExecutor 0.2-0.5 ms of CPU here (measured), as much as the messages of a whole
# lockstep step: 50 checks a second in each of six nodes cost a fifth of the stepping time.
# Before the lockstep starts the checks gate it (discovery, an actuator's duplicate check),
# so they come often; once it runs they only look for timeouts, and a lost robot may be
# declared up to a period late.
STARTUP_WATCHDOG_PERIOD = 0.1
STEPPING_WATCHDOG_PERIOD = 1.0

# Exit codes of a node process.
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_PARAMETER = 2
EXIT_INTERRUPTED = 130  # Ctrl-C or SIGTERM, as shells report a SIGINT


class LockstepNode(Node):
    """A node of the lockstep protocol: it finishes with an exit code and counts bad input.

    It exchanges core snapshots: :meth:`send` publishes a message and posts its snapshot on
    the process's :class:`LocalBus` (if there is one), :meth:`listen` hands the snapshots of
    a topic to a handler, from the bus or converted from DDS messages.
    """

    def __init__(self, name: str, *, bus: LocalBus | None = None, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.bus = bus
        self.finished = False
        self.exit_code = EXIT_OK
        self.rejected: Counter[str] = Counter()
        self.sent: Counter[str] = Counter()  # messages published, by topic
        self.started = False  # the lockstep runs (see start_stepping)
        self._watchdog: tuple[Timer, float] | None = None  # its timer and timeout
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._last_progress = time.monotonic()

    def steady_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        """A timer on wall time (unaffected by /clock)."""
        return self.create_timer(period, callback, clock=self._steady)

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

    def send(self, publisher: Publisher[Any], snapshot: Any, build: Callable[[], Any]) -> None:
        """Publish the message ``build()`` makes of ``snapshot``, and post the snapshot on the bus.

        With a bus the nodes of this process take the snapshot, so the message is built and
        published only when a subscriber over DDS (a recorder, another process) is matched:
        building it costs more than the numerics of some nodes' steps.
        """
        if self.bus is None:
            self._publish(publisher, build)
        else:
            self.publish_watched(publisher, build)
            self.bus.post(publisher.topic_name, snapshot)

    def publish_watched(self, publisher: Publisher[Any], build: Callable[[], Any]) -> None:
        """Publish ``build()`` if some subscriber is matched (the check costs about 1 us)."""
        if publisher.get_subscription_count() > 0:
            self._publish(publisher, build)

    def _publish(self, publisher: Publisher[Any], build: Callable[[], Any]) -> None:
        message = build()
        # rosbags' message objects (the lockstep messages) go out as CDR bytes
        publisher.publish(message if isinstance(message, publisher.msg_type) else encode(message))
        self.sent[publisher.topic_name] += 1

    def listen(
        self,
        message_type: type,
        topic: str,
        qos: QoSProfile,
        handler: Callable[[T], None],
        convert: Callable[..., T],
        *args: Any,
    ) -> None:
        """Call ``handler`` with the snapshot of every message on ``topic``.

        With a bus, the snapshots are the publishers' own. Else each DDS message is taken
        as CDR bytes, decoded by ``fodiff_ros.wire`` and becomes ``convert(message, *args)``;
        one that does not decode or convert is rejected and counted.
        """
        if self.bus is not None:
            self.bus.subscribe(self.resolve_topic_name(topic), self.get_name(), handler)
            return
        name = type_name(message_type)

        def on_message(data: bytes) -> None:
            snapshot = self.accept(topic, self._decoded, convert, data, name, *args)
            if snapshot is not None:
                handler(snapshot)

        self.create_subscription(message_type, topic, on_message, qos, raw=True)

    @staticmethod
    def _decoded(convert: Callable[..., T], data: bytes, name: str, *args: Any) -> T:
        return convert(decode(data, name), *args)

    def subscriber_names(self, topic: str) -> list[str]:
        """Names of the nodes subscribed to ``topic``, over DDS or on the bus."""
        names = [info.node_name for info in self.get_subscriptions_info_by_topic(topic)]
        if self.bus is not None:
            names += self.bus.subscribers(self.resolve_topic_name(topic))
        return names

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
