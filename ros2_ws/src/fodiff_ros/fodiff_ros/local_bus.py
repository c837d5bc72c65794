"""Intra-process delivery: nodes of one process hand each other snapshots, not messages.

rclpy has no intra-process communication (rclcpp has): a message between two nodes of one
process is serialised, taken and rebuilt as Python objects like one between processes, and
in the lockstep graph that costs more than the numerics. With a bus, a node still publishes
every message that has a DDS subscriber (bags, ``ros2 topic echo`` and other processes see
the same topics), and posts the core snapshot the message is made from; nodes of the same
process subscribe to the bus instead of DDS, so they get that very object. The numbers cannot
differ from the DDS path: the conversions keep every float64 bit (tests prove both).

Deliveries are queued and run as executor tasks, a batch at a time, so a handler that
publishes never nests inside another and timers and signals still get their turn between
batches. What the handlers of one delivery post is delivered next as one bundle: a handler
subscribed with :meth:`LocalBus.subscribe_bundle` gets all its snapshots of a bundle in one
call (the field takes the sprays of a step's robots at once, the coordinator their states),
the others one by one. An exception in a handler stops the bus and is kept in
:attr:`LocalBus.failure` for the spinning code to raise (rclpy's EventsExecutor crashes on a
task that raises).

A bus may have a :class:`Viewer` (the live Foxglove view): the nodes build the message of a
topic for it when it asks for one, and hand it over as they would publish it.
"""

from __future__ import annotations

from collections import defaultdict, deque
from collections.abc import Callable
from typing import Any, Protocol

from rclpy.context import Context
from rclpy.node import Node

Handler = Callable[[Any], None]
BundleHandler = Callable[[list[Any]], None]
Bundle = list[tuple[str, Any]]  # (topic, snapshot), in posting order

# Bundles delivered per executor turn before the others (timers, DDS, signals) get theirs:
# about ten lockstep steps (three bundles a step: FieldState, CoverageState, the robots').
BATCH = 30


class Viewer(Protocol):
    """Takes messages of this process's nodes when it wants them (see ``TransportNode``)."""

    def wants_message(self, topic: str) -> bool:
        """True if the message about to be sent on ``topic`` is to be built and shown."""
        ...

    def show(self, topic: str, message: Any) -> None:
        """The message of ``topic`` (rosbags' or rclpy's), built because it was wanted."""
        ...


class LocalBus(Node):
    """Topic -> local subscribers; delivers posted snapshots in posting order.

    It is a node only so that the executor spinning the others runs its deliveries; it has no
    publishers or subscriptions of its own.
    """

    def __init__(self, context: Context | None = None) -> None:
        super().__init__("fodiff_local_bus", context=context)
        # topic -> its handlers of one snapshot, and of a bundle's
        self._routes: dict[str, tuple[list[Handler], list[BundleHandler]]] = {}
        self._subscribers: dict[str, list[str]] = defaultdict(list)
        self._queue: deque[Bundle] = deque()
        self._forming: Bundle = []  # posted since the last bundle was queued
        self._scheduled = False
        self._batch = 0  # deliveries run in batches of BATCH bundles, numbered
        self._delivering = False
        self._subscribed: dict[Any, tuple[int, bool]] = {}  # see dds_subscribed
        self.failure: Exception | None = None
        self.viewer: Viewer | None = None

    def subscribe(self, topic: str, node_name: str, handler: Handler) -> None:
        """Call ``handler(snapshot)`` for every snapshot posted on ``topic`` (a resolved name)."""
        self._routes.setdefault(topic, ([], []))[0].append(handler)
        self._subscribers[topic].append(node_name)

    def subscribe_bundle(self, topic: str, node_name: str, handler: BundleHandler) -> None:
        """Call ``handler(snapshots)`` once per bundle with a snapshot on ``topic``.

        ``snapshots`` are the bundle's snapshots, in posting order, of ``topic`` and of every
        other topic ``handler`` (the same callable, by ``==``) is subscribed to this way.
        """
        self._routes.setdefault(topic, ([], []))[1].append(handler)
        self._subscribers[topic].append(node_name)

    def subscribers(self, topic: str) -> list[str]:
        """Names of the nodes subscribed to ``topic`` on this bus."""
        return list(self._subscribers.get(topic, ()))

    def post(self, topic: str, snapshot: Any) -> None:
        """Queue ``snapshot`` for every subscriber of ``topic``.

        Posted by a handler, it goes out with what the other handlers of the same delivery
        post, as one bundle.
        """
        if self.failure is not None or topic not in self._routes:
            return
        self._forming.append((topic, snapshot))
        if not self._scheduled:  # twice a robot a step: the call only when needed
            self._schedule()

    def dds_subscribed(self, handle: Any) -> bool:
        """Whether a DDS subscriber is matched with the publisher of rclpy ``handle``.

        Outside the bus's deliveries (a node's start, a timer) the middleware's count is read
        at every call. While the bus delivers, it is read at the publisher's first call in
        each batch and kept for the batch: two sends a robot a step asked it 128 times a
        step at 64 robots, a tenth of the step. A subscriber that appears between two
        batches (created by a timer, another task or thread, or matched from another
        process meanwhile) gets every message sent after it; one that appears while a
        batch runs, from the next batch (at most ``BATCH`` bundles, about ten steps, later).
        """
        if not self._delivering:
            return bool(handle.get_subscription_count() > 0)
        read = self._subscribed.get(handle)
        if read is None or read[0] != self._batch:
            read = self._subscribed[handle] = (self._batch, handle.get_subscription_count() > 0)
        return read[1]

    def _schedule(self) -> None:
        if self._scheduled:
            return
        executor = self.executor
        if executor is None:
            raise RuntimeError("the local bus must be added to the executor that spins its nodes")
        self._scheduled = True
        executor.create_task(self._deliver)

    def _deliver(self) -> None:
        # _scheduled stays True meanwhile, so the handlers' posts only gather.
        self._batch += 1
        self._delivering = True
        try:
            for _ in range(BATCH):
                self._queue_formed()
                if not self._queue:
                    break
                self._deliver_bundle(self._queue.popleft())
        except Exception as err:  # kept for the spinning code to raise
            self.failure = err
            self._queue.clear()
            self._forming = []
            self.get_logger().error(f"a local subscriber failed: {err!r}")
        finally:
            self._delivering = False
        self._scheduled = False
        self._queue_formed()
        if self._queue:
            self._schedule()

    def _queue_formed(self) -> None:
        if self._forming:
            self._queue.append(self._forming)
            self._forming = []

    def _deliver_bundle(self, bundle: Bundle) -> None:
        gathered: dict[BundleHandler, list[Any]] = {}
        routes = self._routes
        for topic, snapshot in bundle:  # every topic posted has a route
            handlers, bundle_handlers = routes[topic]
            for handler in handlers:
                handler(snapshot)
            for bundled in bundle_handlers:
                taken = gathered.get(bundled)
                if taken is None:
                    gathered[bundled] = [snapshot]
                else:  # no new list per snapshot, as setdefault's default would be
                    taken.append(snapshot)
        for bundled, snapshots in gathered.items():
            bundled(snapshots)
