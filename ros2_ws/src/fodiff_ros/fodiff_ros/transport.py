"""Message transport of the fodiff nodes: send and listen, over DDS or on the local bus.

A node sends core snapshots and listens for them: over DDS each message travels as CDR bytes
(``fodiff_ros.wire``) and is validated on arrival, on the process's local bus
(``fodiff_ros.local_bus``) the snapshot itself is handed over. Every node and the monitor
use this; the lockstep lifecycle (watchdog, lost robots, finishing) is
``fodiff_ros.lockstep_node``. See docs/architecture.md ("Three layouts").
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from functools import partial
from typing import Any, TypeVar

from rclpy.clock import Clock
from rclpy.clock_type import ClockType
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile
from rclpy.timer import Timer

from fodiff_ros.errors import MessageError
from fodiff_ros.local_bus import LocalBus
from fodiff_ros.pinning import HELD, WriterPins
from fodiff_ros.wire import decode, encode, type_name

T = TypeVar("T")


class TransportNode(Node):
    """A node that exchanges core snapshots and counts the malformed messages it rejects.

    :meth:`send` publishes a message and posts its snapshot on the process's
    :class:`LocalBus` (if there is one), :meth:`listen` hands the snapshots of a topic to a
    handler, from the bus or converted from DDS messages.
    """

    def __init__(self, name: str, *, bus: LocalBus | None = None, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.bus = bus
        self.rejected: Counter[str] = Counter()
        self.sent: Counter[str] = Counter()  # messages published, by topic
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.pins = WriterPins(self, self._judged)  # the writers of the robots' topics (DDS)
        self._takes: dict[str, Callable[[bytes], None]] = {}  # topic -> its DDS message path
        self._routes: dict[Publisher[Any], tuple[str, Any]] = {}  # see _route

    def destroy_node(self) -> None:
        """Destroy the node and the hidden node of its pinned topics."""
        self.pins.destroy()
        super().destroy_node()

    def steady_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        """A timer on wall time (unaffected by /clock)."""
        return self.create_timer(period, callback, clock=self._steady)

    def send(
        self, publisher: Publisher[Any], snapshot: Any, build: Callable[..., Any], *args: Any
    ) -> None:
        """Publish the message ``build(snapshot, *args)`` makes, and post ``snapshot`` on the bus.

        With a bus the nodes of this process take the snapshot, so the message is built and
        published only when a subscriber over DDS (a recorder, another process) is matched
        or the bus's viewer wants it: building it costs more than the numerics of some
        nodes' steps. This runs twice a robot a step, so it asks rclpy nothing but the count
        of matched subscribers, and that at most once a batch (``LocalBus.dds_subscribed``).
        """
        bus = self.bus
        if bus is None:
            self._publish(publisher, build(snapshot, *args))
            return
        topic, handle = self._routes.get(publisher) or self._route(publisher)
        if bus.viewer is not None or bus.dds_subscribed(handle):
            self.publish_watched(publisher, partial(build, snapshot, *args))
        bus.post(topic, snapshot)

    def publish_watched(self, publisher: Publisher[Any], build: Callable[[], Any]) -> None:
        """Publish ``build()`` if some subscriber is matched; show it to the bus's viewer if
        that wants it.

        The count of matched subscribers is the middleware's own, read from the publisher's
        handle: ``Publisher.get_subscription_count`` guards the handle against a destruction
        from another thread, which costs four times the read (the nodes are spun by one
        thread, and a destroyed handle raises). Without a bus it is read at every send; with
        one, as ``LocalBus.dds_subscribed`` says.
        """
        topic, handle = self._route(publisher)
        bus = self.bus
        subscribed = (
            handle.get_subscription_count() > 0 if bus is None else bus.dds_subscribed(handle)
        )
        viewer = None if bus is None else bus.viewer
        shown = viewer is not None and viewer.wants_message(topic)
        if not (subscribed or shown):
            return
        message = build()
        if subscribed:
            self._publish(publisher, message)
        if viewer is not None and shown:
            viewer.show(topic, message)

    def _publish(self, publisher: Publisher[Any], message: Any) -> None:
        # rosbags' message objects (the lockstep messages) go out as CDR bytes
        publisher.publish(message if isinstance(message, publisher.msg_type) else encode(message))
        self.sent[self.topic_of(publisher)] += 1

    def topic_of(self, publisher: Publisher[Any]) -> str:
        """The resolved topic of ``publisher``."""
        return self._route(publisher)[0]

    def _route(self, publisher: Publisher[Any]) -> tuple[str, Any]:
        """The resolved topic of ``publisher`` and its rclpy handle, asked once (rclpy's
        ``topic_name`` asks rcl on every read, which costs more than the bus's delivery)."""
        route = self._routes.get(publisher)
        if route is None:
            route = self._routes[publisher] = (publisher.topic_name, publisher.handle)
        return route

    def listen(
        self,
        message_type: type,
        topic: str,
        qos: QoSProfile,
        handler: Callable[[T], None],
        convert: Callable[..., T],
        *args: Any,
        writer: str | None = None,
    ) -> None:
        """Call ``handler`` with the snapshot of every message on ``topic``.

        With a bus, the snapshots are the publishers' own. Else each DDS message is taken
        as CDR bytes, decoded by ``fodiff_ros.wire`` and becomes ``convert(message, *args)``;
        one that does not decode or convert is rejected and counted. With ``writer`` (a
        node name) the topic is pinned to that node's writer (``fodiff_ros.pinning``):
        messages of any other writer are refused and counted too.
        """
        if self.bus is not None:
            self.bus.subscribe(self.resolve_topic_name(topic), self.get_name(), handler)
            return
        name = type_name(message_type)
        if writer is not None:
            self.pins.watch(message_type, topic, qos, writer)

        def take(data: bytes) -> None:
            snapshot = self.accept(topic, self._decoded, convert, data, name, *args)
            if snapshot is not None:
                handler(snapshot)

        def on_message(data: bytes) -> None:
            if writer is None:
                take(data)
            else:
                self._judged(topic, data, self.pins.refusal(topic, data))

        self._takes[topic] = take
        self.create_subscription(message_type, topic, on_message, qos, raw=True)

    def listen_bundled(
        self,
        message_type: type,
        topic: str,
        qos: QoSProfile,
        handler: Callable[[Sequence[T]], None],
        convert: Callable[..., T],
        *args: Any,
        writer: str | None = None,
    ) -> None:
        """As :meth:`listen`, for a handler of several snapshots at once.

        On the bus ``handler`` gets in one call the snapshots of a bundle on every topic it
        listens to this way (``LocalBus.subscribe_bundle``); over DDS each message alone.
        """
        if self.bus is not None:
            self.bus.subscribe_bundle(self.resolve_topic_name(topic), self.get_name(), handler)
            return
        self.listen(
            message_type, topic, qos, lambda snapshot: handler((snapshot,)), convert, *args,
            writer=writer,
        )

    def _judged(self, topic: str, data: bytes, refusal: str | None) -> None:
        """Take, refuse (counted) or leave held a message of ``topic`` (``WriterPins``)."""
        if refusal is None:
            self._takes[topic](data)
        elif refusal != HELD:
            self.reject(topic, MessageError(f"refused: {refusal}"))

    def release_writer(self, topic: str) -> None:
        """Unpin ``topic`` (its robot is lost); take what a restart of the robot sent so far."""
        take = self._takes.get(topic)
        for data in self.pins.release(topic):
            if take is not None:
                take(data)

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
