"""A separate process that publishes every sample message until it is stopped.

Run by test_messages.py: ``python peer_publisher.py SECONDS``; it publishes each message on
``roundtrip/<Name>`` ten times a second and exits by itself after SECONDS.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.node import Node
from sample_messages import SAMPLES


def main() -> None:
    lifetime = float(sys.argv[1])
    with rclpy.init():
        node = Node("fodiff_peer_publisher")
        publishers = {
            name: (node.create_publisher(type(make()), f"roundtrip/{name}", 10), make())
            for name, make in SAMPLES.items()
        }
        deadline = time.monotonic() + lifetime
        while time.monotonic() < deadline:
            for publisher, message in publishers.values():
                publisher.publish(message)
            rclpy.spin_once(node, timeout_sec=0.1)


if __name__ == "__main__":
    main()
