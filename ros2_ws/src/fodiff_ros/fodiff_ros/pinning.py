"""Writer pinning: a robot's topic is taken only from the writer that announced itself as it.

The PyPI wheels have no DDS-Security, so any process on the domain may publish on a robot's
topics. A subscriber that pins a topic takes its messages only from one writer: the first
whose node has the robot's node name (its announcement, at start or at a rejoin), known by
its GID from then on; messages from any other writer are refused. rclpy gives a message's
writer GID (MessageInfo) only to executors other than the EventsExecutor the nodes spin in,
so each pinned topic has a second subscription on a hidden node that no executor spins:
when the node's own subscription delivers a message, the same message is taken there, with
its writer's GID (docs/design-notes.md, "Faults and impostors").
"""

from __future__ import annotations

import time
from collections import deque
from typing import Any

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription

# Wall seconds to wait for the hidden subscription to hold a message the node already has
# (both readers get it from the same delivery, as a rule at once).
TAKE_WAIT = 0.1
TAKE_PAUSE = 0.0002
PENDING_DEPTH = 1000  # messages taken but not yet delivered by the node's own subscription
HELD = ""  # ``refusal``: a restarted robot's message, held until its old writer is released
# The node name the ROS graph gives an endpoint whose participant's node list has not arrived
# yet (rmw_dds_common): discovery lags, as for an endpoint not in the graph at all.
UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"


def _never_called(message: Any, info: Any) -> None:
    """The hidden subscriptions' callback: no executor spins them."""


class WriterPins:
    """The writer each pinned topic of ``node`` is taken from."""

    def __init__(self, node: Node) -> None:
        self._node = node
        self._hidden: Node | None = None
        self._takers: dict[str, Subscription[Any]] = {}
        self._pending: dict[str, deque[tuple[bytes, bytes]]] = {}
        self._expected: dict[str, str] = {}  # topic -> node name of its rightful writer
        self.pinned: dict[str, bytes] = {}  # topic -> GID of the writer it is taken from
        self._held: dict[str, deque[tuple[bytes, bytes]]] = {}  # a restart's messages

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

        A writer not in the ROS graph yet, or whose node is not known yet (discovery lags), is
        taken but not pinned. A new
        writer of the robot's own node while another is pinned (the robot restarted before
        it was declared lost) is held until ``release``: refused for now, not counted.
        """
        gid = self._writer(topic, data)
        if gid is None:
            return f"its writer is unknown (not taken within {TAKE_WAIT} s)"
        pin = self.pinned.get(topic)
        if pin == gid:
            return None
        name = self._node_of(topic, gid)
        if pin is None and name is None:
            return None
        if name != self._expected[topic]:
            return f"writer {gid.hex()} belongs to node {name!r}, not {self._expected[topic]!r}"
        if pin is None:
            self.pinned[topic] = gid
            return None
        self._held.setdefault(topic, deque(maxlen=PENDING_DEPTH)).append((data, gid))
        return HELD

    def release(self, topic: str) -> list[bytes]:
        """Forget ``topic``'s writer (its robot is lost): the next announcer is pinned.

        Returns the messages held from a restarted writer of the robot's node, now pinned,
        for the node to take in order.
        """
        self.pinned.pop(topic, None)
        held = self._held.pop(topic, deque())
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

    def _node_of(self, topic: str, gid: bytes) -> str | None:
        for endpoint in self._node.get_publishers_info_by_topic(topic):
            if bytes(endpoint.endpoint_gid) == gid:
                name = str(endpoint.node_name)
                return None if name == UNKNOWN_NODE else name
        return None
