"""Writer pinning: a robot's topic is taken only from the writer that announced itself as it.

The PyPI wheels have no DDS-Security, so any process on the domain may publish on a robot's
topics. A subscriber that pins a topic takes its messages only from one writer: the first
whose node has the robot's node name (its announcement, at start or at a rejoin), known by
its GID from then on; messages from any other writer are refused. rclpy gives a message's
writer GID (MessageInfo) only to executors other than the EventsExecutor the nodes spin in,
so each pinned topic has a second subscription on a hidden node that no executor spins:
when the node's own subscription delivers a message, the same message is taken there, with
its writer's GID. A message whose writer the ROS graph cannot name yet (discovery lags) is
held aside, never taken unjudged, and judged by a short timer once the graph names its writer
(docs/design-notes.md, "Faults and impostors").
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from typing import Any, NamedTuple

from rclpy.clock import Clock
from rclpy.clock_type import ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription
from rclpy.timer import Timer

# Wall seconds to wait for the hidden subscription to hold a message the node already has
# (both readers get it from the same delivery, as a rule at once).
TAKE_WAIT = 0.1
TAKE_PAUSE = 0.0002
PENDING_DEPTH = 1000  # messages taken but not yet delivered by the node's own subscription
HELD = ""  # ``refusal``: a message held aside, judged later (a restart's, or an unnamed writer's)
# The node name the ROS graph gives an endpoint whose participant's node list has not arrived
# yet (rmw_dds_common): discovery lags, as for an endpoint not in the graph at all.
UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"
# Wall seconds a message of a writer the graph has not named yet is held before it is refused,
# and the period of the timer that judges such messages once their writer is named.
NAME_WAIT = 2.0
NAME_POLL = 0.005

# What a pinned topic's message comes to: (topic, message, refusal); None takes it.
Decided = Callable[[str, bytes, str | None], None]


class _Unnamed(NamedTuple):
    """A message whose writer's node the graph did not name when it came."""

    data: bytes
    gid: bytes
    since: float  # time.monotonic() of its arrival


def _never_called(message: Any, info: Any) -> None:
    """The hidden subscriptions' callback: no executor spins them."""


class WriterPins:
    """The writer each pinned topic of ``node`` is taken from.

    ``decided`` gets the messages judged after their arrival (those of writers the graph did
    not name in time), in the order they came from each writer.
    """

    def __init__(self, node: Node, decided: Decided) -> None:
        self._node = node
        self._decided = decided
        self._hidden: Node | None = None
        self._takers: dict[str, Subscription[Any]] = {}
        self._pending: dict[str, deque[tuple[bytes, bytes]]] = {}
        self._expected: dict[str, str] = {}  # topic -> node name of its rightful writer
        self.pinned: dict[str, bytes] = {}  # topic -> GID of the writer it is taken from
        self._held: dict[str, list[tuple[bytes, bytes]]] = {}  # a restart's first messages
        self._unnamed: dict[str, deque[_Unnamed]] = {}  # messages of writers not named yet
        self._names: dict[bytes, str] = {}  # writer GID -> its node's name, once the graph named it
        self._poll: Timer | None = None  # judges the unnamed writers' messages while any wait

    def watch(self, message_type: type, topic: str, qos: QoSProfile, writer_node: str) -> None:
        """Pin ``topic`` to the first writer of node ``writer_node`` that publishes on it."""
        if self._hidden is None:
            name = f"_{self._node.get_name()}_writers"  # a leading _ hides a node
            self._hidden = Node(name, context=self._node.context)
        self._takers[topic] = self._hidden.create_subscription(
            message_type, topic, _never_called, qos, raw=True
        )
        self._pending[topic] = deque(maxlen=PENDING_DEPTH)
        self._expected[topic] = writer_node

    def refusal(self, topic: str, data: bytes) -> str | None:
        """Why the message ``data`` just received on ``topic`` is refused; None: take it.

        A message whose writer is not in the ROS graph yet, or whose node the graph does not
        name yet (discovery lags), is held aside (HELD) and judged once the graph names it;
        ``decided`` then gets it, refused if no name came within ``NAME_WAIT``. A new writer
        of the robot's own node while another is pinned (the robot restarted before it was
        declared lost) is held until ``release``: refused for now, not counted.
        """
        gid = self._writer(topic, data)
        if gid is None:
            return f"its writer is unknown (not taken within {TAKE_WAIT} s)"
        if self.pinned.get(topic) == gid:
            return None  # a pinned writer is named: none of its messages waits
        waiting = self._unnamed.setdefault(topic, deque(maxlen=PENDING_DEPTH))
        earlier = any(entry.gid == gid for entry in waiting)  # its messages keep their order
        name = None if earlier else self._node_of(topic, gid)
        if name is None:
            waiting.append(_Unnamed(data, gid, time.monotonic()))
            self._start_poll()
            return HELD
        return self._judge(topic, data, gid, name)

    @property
    def awaiting_names(self) -> int:
        """How many messages wait for the graph to name their writers."""
        return sum(len(waiting) for waiting in self._unnamed.values())

    def judge_unnamed(self) -> None:
        """Judge the held messages whose writers the graph names now (the timer's callback);
        refuse those that waited longer than ``NAME_WAIT``."""
        now, decisions = time.monotonic(), []
        for topic, waiting in self._unnamed.items():
            blocked: set[bytes] = set()  # writers still unnamed: their later messages wait
            for entry in list(waiting):
                if entry.gid in blocked:
                    continue
                name = self._node_of(topic, entry.gid)
                if name is None and now - entry.since <= NAME_WAIT:
                    blocked.add(entry.gid)
                    continue
                waiting.remove(entry)
                refusal = (
                    f"the graph did not name its writer {entry.gid.hex()} within {NAME_WAIT} s"
                    if name is None
                    else self._judge(topic, entry.data, entry.gid, name)
                )
                if refusal != HELD:
                    decisions.append((topic, entry.data, refusal))
        if self._poll is not None and not self.awaiting_names:
            self._poll.cancel()
        for topic, data, refusal in decisions:
            self._decided(topic, data, refusal)

    def release(self, topic: str) -> list[bytes]:
        """Forget ``topic``'s writer (its robot is lost): the next announcer is pinned.

        Returns the messages held from a restarted writer of the robot's node, now pinned,
        for the node to take in order.
        """
        self.pinned.pop(topic, None)
        held = self._held.pop(topic, [])
        if held:
            self.pinned[topic] = held[-1][1]
        return [data for data, gid in held if gid == self.pinned.get(topic)]

    def destroy(self) -> None:
        """Destroy the hidden node."""
        if self._hidden is not None:
            self._hidden.destroy_node()
            self._hidden = None

    def _writer(self, topic: str, data: bytes) -> bytes | None:
        pending, taker = self._pending[topic], self._takers[topic]
        deadline = time.monotonic() + TAKE_WAIT
        while True:
            for index, (taken_data, gid) in enumerate(pending):
                if taken_data == data:
                    del pending[index]
                    return gid
            with taker.handle:
                taken = taker.handle.take_message(taker.msg_type, taker.raw)
            if taken is not None:
                message, info = taken
                writer = info["publisher_gid"]
                pending.append((bytes(message), b"" if writer is None else bytes(writer["data"])))
            elif time.monotonic() > deadline:
                return None
            else:
                time.sleep(TAKE_PAUSE)

    def _judge(self, topic: str, data: bytes, gid: bytes, name: str) -> str | None:
        """``refusal`` of a message whose writer the graph names ``name``."""
        if name != self._expected[topic]:
            return f"writer {gid.hex()} belongs to node {name!r}, not {self._expected[topic]!r}"
        pin = self.pinned.get(topic)
        if pin is None or pin == gid:
            self.pinned[topic] = gid
            return None
        held = self._held.setdefault(topic, [])
        if len(held) < PENDING_DEPTH:  # its first message, its announcement, is the one read
            held.append((data, gid))
        return HELD

    def _start_poll(self) -> None:
        """Judge the unnamed writers' messages every NAME_POLL s while any wait, off the
        callbacks: waiting for a name inside one would block the node's executor."""
        if self._poll is None:
            steady = Clock(clock_type=ClockType.STEADY_TIME)
            self._poll = self._node.create_timer(NAME_POLL, self.judge_unnamed, clock=steady)
        elif self._poll.is_canceled():
            self._poll.reset()

    def _node_of(self, topic: str, gid: bytes) -> str | None:
        """The name of the node of writer ``gid``; None while the graph does not name it.

        Asked of the graph once per writer (a GID is one endpoint's for good): an impostor, or
        a restart held until its loss, sends a message a step.
        """
        name = self._names.get(gid)
        if name is not None:
            return name
        for endpoint in self._node.get_publishers_info_by_topic(topic):
            if bytes(endpoint.endpoint_gid) == gid:
                name = str(endpoint.node_name)
                if name == UNKNOWN_NODE:
                    return None
                self._names[gid] = name
                return name
        return None
