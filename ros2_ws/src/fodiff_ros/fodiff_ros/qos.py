"""Quality-of-service profiles of the fodiff topics.

Lockstep topics are reliable and transient-local with a short history, so that a node that
matches a publisher late (processes started in any order, discovery taking seconds) still
receives the messages published before the match; the protocol has at most a few messages in
flight per topic, far below the depth.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

LOCKSTEP = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=16,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

# Visualisation and /clock: the newest sample matters, nothing waits for them.
LATEST = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
