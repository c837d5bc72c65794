"""Subscribing to a topic known only by name: its message class and a QoS that matches it."""

from __future__ import annotations

import importlib
from typing import Any

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def message_class(type_name: str) -> Any:
    """The rclpy message class of ``pkg/msg/Type``."""
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def matching_qos(node: Node, topic: str, depth: int) -> QoSProfile | None:
    """A reliable QoS compatible with every publisher of ``topic`` (None: no publisher yet).

    Transient-local only if every publisher offers it (a transient-local subscription does
    not match a volatile publisher), so late subscribers still get the retained history.
    """
    publishers = node.get_publishers_info_by_topic(topic)
    if not publishers:
        return None
    transient = all(
        info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for info in publishers
    )
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE,
    )
