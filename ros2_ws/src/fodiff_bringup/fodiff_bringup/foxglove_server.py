"""A Foxglove WebSocket server for the graph's topics: ros2msg schemas, CDR bytes, sim time.

The Foxglove app (and any client of the public Foxglove WebSocket protocol) decodes ROS 2
messages itself from their ``.msg`` definitions, so the server forwards the CDR bytes the
graph already has, untouched. Each topic is advertised as a channel with the ``ros2msg``
schema rosbags generates from the same typestore the recorder writes the bags' schemas with,
every message is logged at its simulated time, and with the ``time`` capability the app's
clock follows the simulated time (``broadcast_time``). A bag can announce its time range,
which makes the app show a playback bar (``playbackControl``).
"""

from __future__ import annotations

import threading
import time
from collections import Counter
from collections.abc import Iterable

import foxglove
from foxglove import Channel, Context, Schema
from foxglove.websocket import (
    Capability,
    ChannelView,
    Client,
    PlaybackState,
    ServerListener,
    WebSocketServer,
)

from fodiff_bringup.serve_options import ServeOptions

MESSAGE_ENCODING = "cdr"
SCHEMA_ENCODING = "ros2msg"
# Wall seconds between two time broadcasts. The SDK queues them with the control messages,
# and a client that falls behind those is disconnected: a time a step (hundreds a second)
# lost the test's client after a few dozen steps. The app redraws at most 60 times a second.
TIME_PERIOD = 0.05
# Messages queued per client before the oldest is dropped (FieldState: 7 KB each).
BACKLOG = 4096


class ServeError(Exception):
    """The server cannot start (port in use, host unknown or not this machine's)."""


def message_definition(type_name: str) -> str:
    """The ``ros2msg`` definition of ``type_name`` with its nested types, as a bag holds it."""
    from fodiff_ros.wire import fodiff_typestore  # noqa: PLC0415 (rosbags: not for headless runs)

    definition, _ = fodiff_typestore().generate_msgdef(type_name, ros_version=2)
    return definition


class Subscriptions(ServerListener):
    """The channels the clients subscribe to, kept from the server's callbacks (its thread).

    :attr:`topics` is replaced whole on every change, so the graph's thread reads it without
    a lock (a set's membership test, about as cheap as checking a DDS publisher's matches).
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._clients: Counter[str] = Counter()  # topic -> subscribed clients
        self.topics: frozenset[str] = frozenset()

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        """A client subscribed to ``channel``."""
        with self._lock:
            self._clients[channel.topic] += 1
            self.topics = frozenset(self._clients)

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:
        """A client unsubscribed from ``channel`` or disconnected."""
        with self._lock:
            self._clients[channel.topic] -= 1
            self._clients = +self._clients  # drops the topics nobody watches any longer
            self.topics = frozenset(self._clients)


class LiveServer:
    """One Foxglove WebSocket server with a channel per topic, in its own SDK context."""

    def __init__(
        self,
        options: ServeOptions,
        topics: Iterable[tuple[str, str]] = (),
        *,
        playback_range: tuple[int, int] | None = None,
        listener: Subscriptions | None = None,
    ) -> None:
        """Start listening.

        Args:
            options: Host and port.
            topics: (topic, ROS type) of the channels to advertise at once. A client that
                subscribes to a channel advertised while it connects sometimes gets nothing
                on it (foxglove-sdk 0.30.3, about one run in three): advertise all that is
                known before telling anyone the address.
            playback_range: First and last simulated time of a bag in ns; announced to the
                clients, with the playback-control capability (``listener`` handles it).
            listener: Callbacks for the clients' requests (default: only the
                subscriptions are kept).

        Raises:
            ServeError: the port is in use, the host unknown or not an address of this machine.
        """
        if not 0 <= options.port <= 65535:
            raise ServeError(f"port {options.port} is out of range (0 to 65535)")
        self.context = Context()
        self.channels: dict[str, Channel] = {}
        self.subscriptions = Subscriptions() if listener is None else listener
        self.logged: Counter[str] = Counter()  # topic -> messages logged
        try:
            self.server: WebSocketServer = foxglove.start_server(
                name="fodiff",
                host=options.host,
                port=options.port,
                capabilities=[Capability.Time],
                server_listener=self.subscriptions,
                context=self.context,
                playback_time_range=playback_range,
                message_backlog_size=BACKLOG,
            )
        except RuntimeError as err:  # the SDK reports every bind failure as one
            reason = str(err).removeprefix("FoxgloveError: ")
            raise ServeError(f"cannot serve on {options.host}:{options.port}: {reason}") from err
        self.url = f"ws://{options.host}:{self.port}"
        self.time_ns = -1  # the newest time told or to tell the clients
        self.told_ns = -1  # the newest time told
        self.told_at = 0.0  # wall time (monotonic) it was told
        for topic, type_name in topics:
            self.advertise(topic, type_name)

    @property
    def port(self) -> int:
        """The port the server listens on (the chosen one when asked for port 0)."""
        return self.server.port

    def advertise(self, topic: str, type_name: str) -> None:
        """Offer ``topic`` (messages of ROS type ``type_name``) to the clients."""
        if topic in self.channels:
            return
        schema = Schema(
            name=type_name,
            encoding=SCHEMA_ENCODING,
            data=message_definition(type_name).encode("utf-8"),
        )
        self.channels[topic] = Channel(
            topic, schema=schema, message_encoding=MESSAGE_ENCODING, context=self.context
        )

    def watched(self, topic: str) -> bool:
        """True while some client is subscribed to ``topic``."""
        return topic in self.subscriptions.topics

    @property
    def watching(self) -> bool:
        """True while some client is subscribed to some channel."""
        return bool(self.subscriptions.topics)

    def log(self, topic: str, data: bytes, time_ns: int) -> None:
        """Send one message's CDR bytes to the clients subscribed to ``topic``."""
        self.channels[topic].log(data, log_time=time_ns)
        self.logged[topic] += 1

    def broadcast_time(self, time_ns: int) -> None:
        """Tell the clients the current (simulated) time, at most once every TIME_PERIOD."""
        self.time_ns = max(self.time_ns, time_ns)
        if time.monotonic() - self.told_at >= TIME_PERIOD:
            self.flush_time()

    def flush_time(self) -> None:
        """Tell the clients the newest time, if they have not been told it yet."""
        if self.time_ns > self.told_ns:
            self.server.broadcast_time(self.time_ns)
            self.told_ns, self.told_at = self.time_ns, time.monotonic()

    def broadcast_playback_state(self, state: PlaybackState) -> None:
        """Tell the clients the state of a bag's playback."""
        self.server.broadcast_playback_state(state)

    def stop(self) -> None:
        """Close every connection and stop listening."""
        self.server.stop()
