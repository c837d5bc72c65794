"""Quality-of-service profiles of the fodiff topics.

Lockstep topics are reliable and transient-local, so that a node that matches a publisher
late (processes started in any order, discovery taking seconds) still receives the messages
published before the match. The protocol itself has at most a few messages in flight per
topic, but listeners that only watch (the monitor, the recorder) may fall behind on a busy
machine; a reliable KEEP_LAST writer drops what a slow reader has not acknowledged once its
history is full, so the history is deep enough for seconds of lag (about 7 MB for FieldState).
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

LOCKSTEP = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1000,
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


def with_depth(qos: QoSProfile, depth: int) -> QoSProfile:
    """``qos`` with a deeper subscriber history (recorders and monitors must not drop)."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=max(depth, qos.depth),
        reliability=qos.reliability,
        durability=qos.durability,
    )

