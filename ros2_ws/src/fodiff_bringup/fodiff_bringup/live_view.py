"""The live view: the graph's topics that a client watches, to a Foxglove server.

A :class:`~fodiff_bringup.tap.TopicTap` like the recorder, but it subscribes over DDS only to
the channels some client of the server is subscribed to (and to ``/clock``, for the time,
while any is), as ``foxglove_bridge`` does: nothing is built for a channel nobody watches.
Alone (``scripts/foxglove_bridge.py``) or beside the monitor of a graph of node processes
(``run_system.py --processes --foxglove``) it forwards every CDR message it receives and
decodes nothing but ``/clock``.

In the process of the graph's nodes (``run_system.py --foxglove``) it is the local bus's
viewer instead: a node builds a message for it only when it :meth:`~LiveViewNode.wants_message`
one, which is at most once every DISPLAY_PERIOD (wall) per watched channel, and every message
of the run's last step; nothing goes over DDS. A person cannot see a thousand frames a second,
and building every message would slow the lockstep by half.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Mapping
from typing import Any

from fodiff_ros.graph import CLOCK_TOPIC, Topic
from fodiff_ros.local_bus import LocalBus
from fodiff_ros.wire import encode
from rclpy.serialization import serialize_message

from fodiff_bringup.foxglove_server import LiveServer
from fodiff_bringup.tap import TopicTap

# Wall seconds between two messages of a channel fed from the bus: 20 frames a second, as
# often as the app is told the time (TIME_PERIOD); the markers and images cost 0.5-1.5 ms each.
DISPLAY_PERIOD = 0.05


class DisplayThrottle:
    """At most one message every ``period`` wall seconds per topic, and all from ``final_ns``.

    ``final_ns`` is the simulated time from which every message is let through: the run's
    last step (ActuatorState(K) is published at t_{K-1}, the others of step K at t_K).
    """

    def __init__(self, period: float, final_ns: int) -> None:
        self.period = period
        self.final_ns = final_ns
        self.shown_at: dict[str, float] = {}  # topic -> wall time (monotonic) of its last

    def due(self, topic: str, sim_time_ns: int, now: float) -> bool:
        """True if a message of ``topic`` at ``sim_time_ns`` is to be shown at wall ``now``."""
        last = self.shown_at.get(topic)
        return last is None or now - last >= self.period or sim_time_ns >= self.final_ns

    def shown(self, topic: str, now: float) -> None:
        """A message of ``topic`` was shown at wall ``now``."""
        self.shown_at[topic] = now


def cdr_bytes(message: Any) -> bytes:
    """The CDR bytes of a message: one of rosbags' (the lockstep topics) or of rclpy's."""
    return encode(message) if hasattr(message, "__msgtype__") else serialize_message(message)


class LiveViewNode(TopicTap):
    """Serves the watched topics' messages on ``server``, at their simulated time."""

    def __init__(
        self,
        server: LiveServer,
        topics: Mapping[str, Topic],
        *,
        bus: LocalBus | None = None,
        final_ns: int = 0,
        clock: Callable[[], float] = time.monotonic,
        **kwargs: Any,
    ) -> None:
        """Advertise ``topics`` (name -> Topic) at once, later any other.

        Args:
            server: The Foxglove server.
            topics: The graph's topics.
            bus: The local bus of the graph's nodes in this process: ``topics`` then come
                from their publishers (this node is the bus's viewer), not over DDS.
            final_ns: With ``bus``: the simulated time from which every message is shown
                (see :class:`DisplayThrottle`).
            clock: The wall clock of the throttle.
            kwargs: For ``rclpy.node.Node``.
        """
        super().__init__("fodiff_live_view", **kwargs)
        self.server = server
        self.from_bus = frozenset(topics) if bus is not None else frozenset()
        self.throttle = DisplayThrottle(DISPLAY_PERIOD, final_ns)
        self.clock = clock
        self.built: Counter[str] = Counter()  # topic -> messages a node built for this view
        if bus is not None:
            bus.viewer = self
        self.tap(topics)

    def open_topic(self, topic: str, type_name: str) -> None:
        self.server.advertise(topic, type_name)

    def wants(self, topic: str) -> bool:
        """Over DDS: a watched topic not fed by the bus, and /clock while any is watched."""
        if topic in self.from_bus:
            return False
        return self.server.watched(topic) or (topic == CLOCK_TOPIC and self.server.watching)

    def take(self, topic: str, time_ns: int, data: bytes) -> None:
        self.server.log(topic, data, time_ns)

    def on_clock(self, time_ns: int) -> None:
        self.server.broadcast_time(time_ns)

    def wants_message(self, topic: str) -> bool:
        """From the bus: True if a node is to build its message of ``topic`` for :meth:`show`.

        Asked for every message of every node (eleven a step): the common answers are quick.
        """
        watched = self.server.subscriptions.topics
        if topic not in watched:
            # the time while anything is watched, for the clients and the messages' log times
            return topic == CLOCK_TOPIC and bool(watched)
        return topic == CLOCK_TOPIC or self.throttle.due(topic, self.sim_time_ns, self.clock())

    def show(self, topic: str, message: Any) -> None:
        """From the bus: a message a node built because :meth:`wants_message` said so."""
        self.built[topic] += 1
        if topic == CLOCK_TOPIC:
            self.sim_time_ns = message.clock.sec * 1_000_000_000 + message.clock.nanosec
            self.on_clock(self.sim_time_ns)
        now = self.clock()
        if self.server.watched(topic) and self.throttle.due(topic, self.sim_time_ns, now):
            self.take(topic, self.sim_time_ns, cdr_bytes(message))
            self.taken[topic] += 1
            self.throttle.shown(topic, now)

    def destroy_node(self) -> None:
        """Tell the clients the last simulated time, then leave the graph."""
        self.server.flush_time()
        super().destroy_node()
